#include "io/frame_file.h"

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>

#include "io/json_input.h"
#include "util/error.h"
#include "util/output.h"

namespace fs = std::filesystem;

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
  const std::string allowed = "a .msf file written by millsim run";
  std::error_code ec;
  const bool regular = fs::is_regular_file(path, ec);
  const std::uintmax_t file_bytes = regular ? fs::file_size(path, ec) : 0;
  std::ifstream in(path, std::ios::binary);
  if (!regular || ec || !in)
    throw InputError(path + ": cannot open frame file" + (ec ? " (" + ec.message() + ")" : std::string()) + "; allowed: " + allowed);
  char magic[8];
  std::uint64_t hlen = 0;
  if (!in.read(magic, 8) || std::memcmp(magic, "MSFRAME1", 8) != 0)
    throw InputError(path + ": not a millsim frame file (bad magic); allowed: " + allowed);
  if (!get(in, hlen) || hlen > file_bytes - 16 || hlen > (1u << 28))
    throw InputError(path + ": byte 8: header length " + std::to_string(hlen) + " does not fit the file of " + std::to_string(file_bytes) +
                     " bytes; allowed: " + allowed);
  std::string header(hlen, '\0');
  if (!in.read(header.data(), std::streamsize(hlen))) throw InputError(path + ": truncated frame header; allowed: " + allowed);
  nlohmann::json h;
  try {
    h = nlohmann::json::parse(header);
  } catch (const std::exception& e) {
    throw InputError(path + ": byte 16: bad frame header (" + std::string(e.what()) + "); allowed: " + allowed);
  }
  const JsonField head(h, path + ": header");
  head.object();
  StoredFrame s;
  Frame& f = s.frame;
  // The particle count must match the bytes that follow: 11 doubles and one species byte each.
  const std::uint64_t data_bytes = file_bytes - 16 - hlen;
  constexpr std::uint64_t kBytesPerParticle = 11 * sizeof(double) + 1;
  const std::uint64_t n = head.at("particles").count(std::uint64_t(1) << 40);
  if (n * kBytesPerParticle != data_bytes)
    head.at("particles")
        .fail(std::to_string(n) + " particles need " + std::to_string(n * kBytesPerParticle) + " bytes of data, the file holds " +
                  std::to_string(data_bytes),
              allowed);
  f.step = head.at("step").integer(0, std::numeric_limits<std::int64_t>::max());
  f.time_s = head.at("time_s").number();
  auto optional_number = [&](const char* key) { return head.has(key) ? head.at(key).number_or_nan() : 0.0; };
  auto optional_string = [&](const char* key) { return head.has(key) ? head.at(key).string() : std::string(); };
  f.dt_s = optional_number("dt_s");
  f.drum_angle_rad = head.at("drum_angle_rad").number();
  f.drum_speed_rad_s = optional_number("drum_speed_rad_s");
  f.drum_torque_Nm = optional_number("drum_torque_Nm");
  if (!std::isfinite(f.time_s) || !std::isfinite(f.drum_angle_rad)) head.fail("time_s or drum_angle_rad is not finite", "finite numbers");
  s.engine = optional_string("engine");
  s.scene_name = optional_string("scene");
  s.scene_toml = optional_string("scene_toml");
  auto props = std::make_shared<ParticleProps>();
  const std::uint64_t data_start = 16 + hlen;
  for (auto* arr : {&f.position_m, &f.velocity_m_s, &f.omega_rad_s}) {
    arr->resize(n);
    for (auto& v : *arr)
      if (!in.read(reinterpret_cast<char*>(v.data()), 3 * sizeof(double))) throw InputError(path + ": truncated frame data; allowed: " + allowed);
  }
  props->radius_m.resize(n);
  props->mass_kg.resize(n);
  props->species.resize(n);
  if (!in.read(reinterpret_cast<char*>(props->radius_m.data()), std::streamsize(n * sizeof(double))) ||
      !in.read(reinterpret_cast<char*>(props->mass_kg.data()), std::streamsize(n * sizeof(double))))
    throw InputError(path + ": truncated frame data; allowed: " + allowed);
  const std::uint64_t radius_at = data_start + 9 * sizeof(double) * n, mass_at = radius_at + sizeof(double) * n;
  for (size_t i = 0; i < n; ++i) {
    if (!f.position_m[i].allFinite() || !f.velocity_m_s[i].allFinite() || !f.omega_rad_s[i].allFinite())
      throw InputError(path + ": particle " + std::to_string(i) + ": a position or velocity is not finite; allowed: " + allowed);
    if (!(props->radius_m[i] > 0 && props->radius_m[i] < 1e3))
      throw InputError(path + ": byte " + std::to_string(radius_at + 8 * i) + ": particle " + std::to_string(i) + ": radius " +
                       std::to_string(props->radius_m[i]) + " m; allowed: 0 < radius < 1000 m");
    if (!(props->mass_kg[i] > 0 && std::isfinite(props->mass_kg[i])))
      throw InputError(path + ": byte " + std::to_string(mass_at + 8 * i) + ": particle " + std::to_string(i) + ": mass " +
                       std::to_string(props->mass_kg[i]) + " kg; allowed: a finite mass > 0 kg");
  }
  for (size_t i = 0; i < n; ++i) {
    std::uint8_t sp = 0;
    if (!get(in, sp) || sp > 1)
      throw InputError(path + ": byte " + std::to_string(mass_at + 8 * n + i) + ": particle " + std::to_string(i) +
                       ": bad species; allowed: 0 (ball) or 1 (coal)");
    props->species[i] = static_cast<Species>(sp);
    props->inertia_kg_m2.push_back(0.4 * props->mass_kg[i] * props->radius_m[i] * props->radius_m[i]);
    if (props->species[i] == Species::Ball) ++props->balls;
  }
  f.props = props;
  f.contacts.assign(n, 0);
  return s;
}

}  // namespace millsim
