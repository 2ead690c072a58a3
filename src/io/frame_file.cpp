#include "io/frame_file.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <sstream>

#include "io/input_file.h"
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

/// The optional per-particle arrays after the species bytes, in this order where present: the contact count
/// (u16), then the particle fields (f64 each; kParticleFields[a - 1] is array a).
constexpr std::array<const char*, 4> kArrayNames = {"contacts", kParticleFields[0].name, kParticleFields[1].name, kParticleFields[2].name};

/// Bytes per particle of array a of kArrayNames.
std::uint64_t array_bytes(std::size_t a) { return a == 0 ? sizeof(std::uint16_t) : sizeof(double); }

/// Which of kArrayNames the frame carries: the contact count where the engine counted, the fields where the
/// scene asked.
std::vector<std::size_t> frame_arrays(const Frame& f) {
  std::vector<std::size_t> a;
  if (f.contacts.size() == f.size() && f.size() > 0) a.push_back(0);
  for (std::size_t k = 0; k < 3; ++k)
    if ((f.*kParticleFields[k].values).size() == f.size() && f.size() > 0) a.push_back(k + 1);
  return a;
}

}  // namespace

void write_frame_binary(const std::string& path, const Frame& f, const std::string& engine, const std::string& scene_name,
                        const std::string& scene_toml) {
  nlohmann::json h;
  const std::vector<std::size_t> arrays = frame_arrays(f);
  h["format"] = arrays.empty() ? "millsim frame 1" : "millsim frame 2";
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
  if (!arrays.empty()) {
    nlohmann::json names = nlohmann::json::array();
    for (std::size_t a : arrays) names.push_back(kArrayNames[a]);
    h["arrays"] = names;
  }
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
  for (std::size_t a : arrays) {
    if (a == 0)
      o.write(reinterpret_cast<const char*>(f.contacts.data()), std::streamsize(f.size() * sizeof(std::uint16_t)));
    else
      o.write(reinterpret_cast<const char*>((f.*kParticleFields[a - 1].values).data()), std::streamsize(f.size() * sizeof(double)));
  }
  file.commit();
}

namespace {

/// What a frame file may be, for the messages.
const std::string kAllowed = "a .msf file written by millsim run";

/// The frame file at path, read by the reader rule (io/input_file.h); its size in bytes into file_bytes.
std::istringstream open_frame(const std::string& path, std::uintmax_t& file_bytes) {
  std::string bytes;
  try {
    bytes = read_input_file(path, kMaxBinaryFileBytes, kAllowed);
  } catch (const InputError& e) {
    throw InputError(std::string("cannot open frame file ") + e.what());
  }
  file_bytes = bytes.size();
  return std::istringstream(std::move(bytes), std::ios::binary);
}

/// The magic, the header length and the JSON header of the file, parsed; its length into hlen.
nlohmann::json read_header(std::istream& in, const std::string& path, std::uintmax_t file_bytes, std::uint64_t& hlen) {
  char magic[8];
  hlen = 0;
  if (!in.read(magic, 8) || std::memcmp(magic, "MSFRAME1", 8) != 0)
    throw InputError(path + ": not a millsim frame file (bad magic); allowed: " + kAllowed);
  if (!get(in, hlen) || hlen > file_bytes - 16 || hlen > (1u << 28))
    throw InputError(path + ": byte 8: header length " + std::to_string(hlen) + " does not fit the file of " + std::to_string(file_bytes) +
                     " bytes; allowed: " + kAllowed);
  std::string header(hlen, '\0');
  if (!in.read(header.data(), std::streamsize(hlen))) throw InputError(path + ": truncated frame header; allowed: " + kAllowed);
  try {
    return nlohmann::json::parse(header);
  } catch (const std::exception& e) {
    throw InputError(path + ": byte 16: bad frame header (" + std::string(e.what()) + "); allowed: " + kAllowed);
  }
}

/// The header's optional arrays (indices into kArrayNames), each named at most once and in kArrayNames' order.
std::vector<std::size_t> header_arrays(const JsonField& head) {
  std::vector<std::size_t> a;
  if (!head.has("arrays")) return a;
  const JsonField names = head.at("arrays");
  std::string allowed = "a list of names from ";
  for (const char* n : kArrayNames) allowed += std::string(n) + ", ";
  allowed += "each at most once, in that order";
  for (const auto& e : names.array()) {
    if (!e.is_string()) names.fail("a member is not a string", allowed);
    const std::string name = e.get<std::string>();
    const auto it = std::find(kArrayNames.begin(), kArrayNames.end(), name);
    if (it == kArrayNames.end()) names.fail("unknown array '" + name + "'", allowed);
    const std::size_t k = std::size_t(it - kArrayNames.begin());
    if (!a.empty() && k <= a.back()) names.fail("'" + name + "' twice or out of order", allowed);
    a.push_back(k);
  }
  return a;
}

/// The header's particle count, which must match the data_bytes that follow it: 11 doubles and one species
/// byte each, and the listed arrays.
std::uint64_t particle_count(const JsonField& head, const std::vector<std::size_t>& arrays, std::uint64_t data_bytes) {
  std::uint64_t kBytesPerParticle = 11 * sizeof(double) + 1;
  for (std::size_t a : arrays) kBytesPerParticle += array_bytes(a);
  const std::uint64_t n = head.at("particles").count(std::uint64_t(1) << 40);
  if (n * kBytesPerParticle != data_bytes)
    head.at("particles")
        .fail(std::to_string(n) + " particles need " + std::to_string(n * kBytesPerParticle) + " bytes of data, the file holds " +
                  std::to_string(data_bytes),
              kAllowed);
  return n;
}

/// The frame's step, clock and drum, and what the header says about its run.
void read_header_fields(const JsonField& head, StoredFrame& s) {
  Frame& f = s.frame;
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
}

/// The n particles' positions, velocities, spins, radii and masses.
void read_arrays(std::istream& in, const std::string& path, std::uint64_t n, Frame& f, ParticleProps& props) {
  for (auto* arr : {&f.position_m, &f.velocity_m_s, &f.omega_rad_s}) {
    arr->resize(n);
    for (auto& v : *arr)
      if (!in.read(reinterpret_cast<char*>(v.data()), 3 * sizeof(double))) throw InputError(path + ": truncated frame data; allowed: " + kAllowed);
  }
  props.radius_m.resize(n);
  props.mass_kg.resize(n);
  props.species.resize(n);
  if (!in.read(reinterpret_cast<char*>(props.radius_m.data()), std::streamsize(n * sizeof(double))) ||
      !in.read(reinterpret_cast<char*>(props.mass_kg.data()), std::streamsize(n * sizeof(double))))
    throw InputError(path + ": truncated frame data; allowed: " + kAllowed);
}

/// Refuses a particle with a non-finite state or a bad radius or mass (radius_at, mass_at: the file's byte
/// offsets of the radii and the masses).
void check_particles(const std::string& path, const Frame& f, const ParticleProps& props, std::uint64_t radius_at, std::uint64_t mass_at) {
  for (size_t i = 0; i < props.radius_m.size(); ++i) {
    if (!f.position_m[i].allFinite() || !f.velocity_m_s[i].allFinite() || !f.omega_rad_s[i].allFinite())
      throw InputError(path + ": particle " + std::to_string(i) + ": a position or velocity is not finite; allowed: " + kAllowed);
    if (!(props.radius_m[i] > 0 && props.radius_m[i] < 1e3))
      throw InputError(path + ": byte " + std::to_string(radius_at + 8 * i) + ": particle " + std::to_string(i) + ": radius " +
                       std::to_string(props.radius_m[i]) + " m; allowed: 0 < radius < 1000 m");
    if (!(props.mass_kg[i] > 0 && std::isfinite(props.mass_kg[i])))
      throw InputError(path + ": byte " + std::to_string(mass_at + 8 * i) + ": particle " + std::to_string(i) + ": mass " +
                       std::to_string(props.mass_kg[i]) + " kg; allowed: a finite mass > 0 kg");
  }
}

/// The particles' species bytes (species_at: the file's byte offset of the first), their inertia and the
/// ball count.
void read_species(std::istream& in, const std::string& path, std::uint64_t species_at, ParticleProps& props) {
  for (size_t i = 0; i < props.species.size(); ++i) {
    std::uint8_t sp = 0;
    if (!get(in, sp) || sp > 1)
      throw InputError(path + ": byte " + std::to_string(species_at + i) + ": particle " + std::to_string(i) +
                       ": bad species; allowed: 0 (ball) or 1 (coal)");
    props.species[i] = static_cast<Species>(sp);
    props.inertia_kg_m2.push_back(0.4 * props.mass_kg[i] * props.radius_m[i] * props.radius_m[i]);
    if (props.species[i] == Species::Ball) ++props.balls;
  }
}

/// The optional arrays listed in the header, from byte `at` of the file on: the contact counts and the
/// particle fields (refused where one is negative or not finite).
void read_optional_arrays(std::istream& in, const std::string& path, const std::vector<std::size_t>& arrays, std::uint64_t n, std::uint64_t at,
                          Frame& f) {
  for (std::size_t a : arrays) {
    bool ok = true;
    if (a == 0) {
      f.contacts.resize(n);
      ok = bool(in.read(reinterpret_cast<char*>(f.contacts.data()), std::streamsize(n * sizeof(std::uint16_t))));
    } else {
      std::vector<double>& v = f.*kParticleFields[a - 1].values;
      v.resize(n);
      ok = bool(in.read(reinterpret_cast<char*>(v.data()), std::streamsize(n * sizeof(double))));
      for (std::uint64_t i = 0; ok && i < n; ++i)
        if (!(v[i] >= 0 && std::isfinite(v[i])))
          throw InputError(path + ": byte " + std::to_string(at + 8 * i) + ": particle " + std::to_string(i) + ": " + kArrayNames[a] + " " +
                           std::to_string(v[i]) + "; allowed: a finite value >= 0");
    }
    if (!ok) throw InputError(path + ": truncated frame data; allowed: " + kAllowed);
    at += n * array_bytes(a);
  }
}

}  // namespace

StoredFrame read_frame_binary(const std::string& path) {
  std::uintmax_t file_bytes = 0;
  std::istringstream in = open_frame(path, file_bytes);
  std::uint64_t hlen = 0;
  const nlohmann::json h = read_header(in, path, file_bytes, hlen);
  const JsonField head(h, path + ": header");
  head.object();
  StoredFrame s;
  Frame& f = s.frame;
  const std::vector<std::size_t> arrays = header_arrays(head);
  const std::uint64_t n = particle_count(head, arrays, file_bytes - 16 - hlen);
  read_header_fields(head, s);
  // The particles: the arrays, their checks, the species.
  auto props = std::make_shared<ParticleProps>();
  read_arrays(in, path, n, f, *props);
  const std::uint64_t data_start = 16 + hlen;
  const std::uint64_t radius_at = data_start + 9 * sizeof(double) * n, mass_at = radius_at + sizeof(double) * n;
  check_particles(path, f, *props, radius_at, mass_at);
  read_species(in, path, mass_at + 8 * n, *props);
  f.props = props;
  f.contacts.assign(n, 0);
  read_optional_arrays(in, path, arrays, n, mass_at + 9 * n, f);
  return s;
}

}  // namespace millsim
