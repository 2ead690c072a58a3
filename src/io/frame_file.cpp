#include "io/frame_file.h"

#include <cstring>
#include <fstream>
#include <nlohmann/json.hpp>

#include "util/error.h"
#include "util/output.h"

namespace millsim {
namespace {

template <class T>
void put(std::ostream& o, const T& v) {
  o.write(reinterpret_cast<const char*>(&v), sizeof(T));
}
template <class T>
bool get(std::istream& in, T& v) {
  return static_cast<bool>(in.read(reinterpret_cast<char*>(&v), sizeof(T)));
}

}  // namespace

void write_frame_binary(const std::string& path, const Frame& f, const std::string& engine, const std::string& scene_name,
                        const std::string& scene_toml) {
  nlohmann::json h;
  h["format"] = "millsim frame 1";
  h["step"] = f.step;
  h["time_s"] = f.time_s;
  h["dt_s"] = f.dt_s;
  h["drum_angle_rad"] = f.drum_angle_rad;
  h["drum_speed_rad_s"] = f.drum_speed_rad_s;
  h["drum_torque_Nm"] = f.drum_torque_Nm;
  h["particles"] = f.size();
  h["engine"] = engine;
  h["scene"] = scene_name;
  h["scene_toml"] = scene_toml;
  const std::string header = h.dump();
  AtomicFile file(path);
  std::ostream& o = file.stream();
  o.write("MSFRAME1", 8);
  put(o, static_cast<std::uint64_t>(header.size()));
  o.write(header.data(), std::streamsize(header.size()));
  const auto& P = *f.props;
  for (const auto* arr : {&f.position_m, &f.velocity_m_s, &f.omega_rad_s})
    for (const auto& v : *arr) o.write(reinterpret_cast<const char*>(v.data()), 3 * sizeof(double));
  o.write(reinterpret_cast<const char*>(P.radius_m.data()), std::streamsize(P.size() * sizeof(double)));
  o.write(reinterpret_cast<const char*>(P.mass_kg.data()), std::streamsize(P.size() * sizeof(double)));
  for (Species s : P.species) put(o, static_cast<std::uint8_t>(s));
  file.commit();
}

StoredFrame read_frame_binary(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path + ": cannot open frame file; allowed: a .msf file written by millsim run");
  char magic[8];
  std::uint64_t hlen = 0;
  if (!in.read(magic, 8) || std::memcmp(magic, "MSFRAME1", 8) != 0 || !get(in, hlen) || hlen > (1u << 28))
    throw InputError(path + ": not a millsim frame file (bad magic); allowed: a .msf file written by millsim run");
  std::string header(hlen, '\0');
  if (!in.read(header.data(), std::streamsize(hlen))) throw InputError(path + ": truncated frame header");
  nlohmann::json h;
  try {
    h = nlohmann::json::parse(header);
  } catch (const std::exception& e) {
    throw InputError(path + ": bad frame header: " + e.what());
  }
  StoredFrame s;
  Frame& f = s.frame;
  const size_t n = h.at("particles").get<size_t>();
  f.step = h.at("step").get<std::int64_t>();
  f.time_s = h.at("time_s").get<double>();
  f.dt_s = h.value("dt_s", 0.0);
  f.drum_angle_rad = h.at("drum_angle_rad").get<double>();
  f.drum_speed_rad_s = h.value("drum_speed_rad_s", 0.0);
  f.drum_torque_Nm = h.value("drum_torque_Nm", 0.0);
  s.engine = h.value("engine", "");
  s.scene_name = h.value("scene", "");
  s.scene_toml = h.value("scene_toml", "");
  auto props = std::make_shared<ParticleProps>();
  for (auto* arr : {&f.position_m, &f.velocity_m_s, &f.omega_rad_s}) {
    arr->resize(n);
    for (auto& v : *arr)
      if (!in.read(reinterpret_cast<char*>(v.data()), 3 * sizeof(double))) throw InputError(path + ": truncated frame data");
  }
  props->radius_m.resize(n);
  props->mass_kg.resize(n);
  props->species.resize(n);
  if (!in.read(reinterpret_cast<char*>(props->radius_m.data()), std::streamsize(n * sizeof(double))) ||
      !in.read(reinterpret_cast<char*>(props->mass_kg.data()), std::streamsize(n * sizeof(double))))
    throw InputError(path + ": truncated frame data");
  for (size_t i = 0; i < n; ++i) {
    std::uint8_t sp = 0;
    if (!get(in, sp) || sp > 1) throw InputError(path + ": truncated or bad species data");
    props->species[i] = static_cast<Species>(sp);
    props->inertia_kg_m2.push_back(0.4 * props->mass_kg[i] * props->radius_m[i] * props->radius_m[i]);
    if (props->species[i] == Species::Ball) ++props->balls;
  }
  f.props = props;
  f.contacts.assign(n, 0);
  return s;
}

void write_frame_vtk(const std::string& path, const Frame& f) {
  AtomicFile file(path);
  auto& o = file.stream();
  o.precision(7);
  const size_t n = f.size();
  o << "# vtk DataFile Version 3.0\nmillsim frame t = " << f.time_s << " s, drum angle = " << f.drum_angle_rad
    << " rad\nASCII\nDATASET POLYDATA\nPOINTS " << n << " double\n";
  for (const auto& p : f.position_m) o << p.x() << ' ' << p.y() << ' ' << p.z() << '\n';
  o << "VERTICES " << n << ' ' << 2 * n << '\n';
  for (size_t i = 0; i < n; ++i) o << "1 " << i << '\n';
  o << "POINT_DATA " << n << "\nSCALARS radius_m double 1\nLOOKUP_TABLE default\n";
  for (double r : f.props->radius_m) o << r << '\n';
  o << "SCALARS species int 1\nLOOKUP_TABLE default\n";
  for (Species s : f.props->species) o << int(s) << '\n';
  o << "SCALARS speed_m_s double 1\nLOOKUP_TABLE default\n";
  for (const auto& v : f.velocity_m_s) o << v.norm() << '\n';
  o << "VECTORS velocity_m_s double\n";
  for (const auto& v : f.velocity_m_s) o << v.x() << ' ' << v.y() << ' ' << v.z() << '\n';
  file.commit();
}

}  // namespace millsim
