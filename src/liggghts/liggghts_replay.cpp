#include "liggghts/liggghts_replay.h"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <optional>
#include <regex>
#include <sstream>

#include "engine/dem/dem_walls.h"
#include "engine/drum_geometry.h"
#include "engine/dem/neighbor_list.h"
#include "io/input_file.h"
#include "liggghts/liggghts_case.h"
#include "util/error.h"
#include "util/output.h"

namespace fs = std::filesystem;

namespace millsim {

namespace {

/// A whole decimal integer (optional sign, blanks around it), or nothing.
std::optional<long> whole_integer(const std::string& text) {
  const char* b = text.data();
  const char* e = b + text.size();
  while (b < e && std::isspace(static_cast<unsigned char>(*b))) ++b;
  while (e > b && std::isspace(static_cast<unsigned char>(e[-1]))) --e;
  if (b < e && *b == '+') ++b;
  long v = 0;
  const auto [end, ec] = std::from_chars(b, e, v);
  if (ec != std::errc() || end != e || b == e) return std::nullopt;
  return v;
}

}  // namespace

LiggghtsDump read_liggghts_dump(const std::string& path) {
  const std::uint64_t file_bytes = check_input_file(path, kMaxTableFileBytes, "a dump of millsim's LIGGGHTS case");
  std::ifstream f = open_input_file(path, kMaxTableFileBytes, "a dump of millsim's LIGGGHTS case");
  LiggghtsDump d;
  std::string line;
  long n = -1, lineno = 0;
  auto bad = [&](const std::string& what) {
    return InputError(path + ":" + std::to_string(lineno) + ": " + what + "; allowed: a dump of millsim's LIGGGHTS case");
  };
  auto next_line = [&](const char* after) {
    if (!std::getline(f, line)) throw bad(std::string("the file ends after ") + after);
    ++lineno;
  };
  bool have_step = false;
  while (std::getline(f, line)) {
    ++lineno;
    if (line.rfind("ITEM: TIMESTEP", 0) == 0) {
      next_line("ITEM: TIMESTEP");
      const auto v = whole_integer(line);
      if (!v || *v < 0) throw bad("TIMESTEP '" + line.substr(0, 40) + "' is not a step number");
      d.step = *v, have_step = true;
    } else if (line.rfind("ITEM: NUMBER OF ATOMS", 0) == 0) {
      next_line("ITEM: NUMBER OF ATOMS");
      const auto v = whole_integer(line);
      if (!v || *v < 0) throw bad("NUMBER OF ATOMS '" + line.substr(0, 40) + "' is not a count");
      // Every atom is a line of 13 numbers, at least 26 bytes: a count the file cannot hold is refused
      // before anything is allocated for it.
      if (std::uintmax_t(*v) > file_bytes / 26) throw bad(std::to_string(*v) + " atoms cannot fit in " + std::to_string(file_bytes) + " bytes");
      n = *v;
    } else if (line.rfind("ITEM: ATOMS", 0) == 0) {
      if (line.find("id type radius mass x y z vx vy vz omegax omegay omegaz") == std::string::npos) throw bad("unexpected columns '" + line + "'");
      if (n < 0) throw bad("ATOMS before NUMBER OF ATOMS");
      if (!have_step) throw bad("ATOMS before TIMESTEP");
      d.id.resize(size_t(n)), d.radius_m.resize(size_t(n)), d.mass_kg.resize(size_t(n)), d.x_m.resize(size_t(n)), d.v_m_s.resize(size_t(n)),
          d.omega_rad_s.resize(size_t(n));
      for (long i = 0; i < n; ++i) {
        if (!std::getline(f, line)) throw bad("the file ends after " + std::to_string(i) + " of " + std::to_string(n) + " atoms");
        ++lineno;
        std::istringstream s(line);
        int type = 0;
        auto& x = d.x_m[size_t(i)];
        auto& v = d.v_m_s[size_t(i)];
        auto& w = d.omega_rad_s[size_t(i)];
        if (!(s >> d.id[size_t(i)] >> type >> d.radius_m[size_t(i)] >> d.mass_kg[size_t(i)] >> x.x() >> x.y() >> x.z() >> v.x() >> v.y() >> v.z() >>
              w.x() >> w.y() >> w.z()))
          throw bad("not 13 numbers");
      }
      return d;
    }
  }
  throw bad("no ATOMS section");
}

std::map<long, double> read_liggghts_torque(const std::string& path) {
  std::ifstream f = open_input_file(path, kMaxTableFileBytes, "the torque file the LIGGGHTS run writes (fix ave/time ... file torque.txt)");
  std::map<long, double> m;
  std::string line;
  long lineno = 0;
  while (std::getline(f, line)) {
    ++lineno;
    if (line.find_first_not_of(" \t\r") == std::string::npos || line[0] == '#') continue;
    std::istringstream s(line);
    long step;
    double t;
    std::string rest;
    if (!(s >> step >> t) || (s >> rest) || step < 0 || !std::isfinite(t))
      throw InputError(path + ":" + std::to_string(lineno) + ": '" + line.substr(0, 60) +
                       "': expected 'step torque'; allowed: the torque file of fix ave/time (a step number and a finite torque in N m per line)");
    m[step] = t;
  }
  if (m.empty()) throw InputError(path + ": no torque rows; allowed: the torque file of the finished LIGGGHTS run");
  return m;
}

LiggghtsLog read_liggghts_log(const std::string& log_path) {
  LiggghtsLog out;
  if (!is_input_file(log_path)) return out;  // no log: nothing it says
  std::ifstream f = open_input_file(log_path, kMaxTableFileBytes, "the log.liggghts of the LIGGGHTS run");
  // "Loop time of 12.3 on 2 procs for 19950 steps with 2976 atoms"
  const std::regex loop(R"(^Loop time of ([0-9.eE+-]+) on ([0-9]+) procs for ([0-9]+) steps with ([0-9]+) atoms)");
  for (std::string line; std::getline(f, line);) {
    std::smatch m;
    if (!std::regex_search(line, m, loop)) continue;
    out.loop_s += std::strtod(m[1].str().c_str(), nullptr);
    out.ranks = int(std::strtol(m[2].str().c_str(), nullptr, 10));
    out.steps += std::strtol(m[3].str().c_str(), nullptr, 10);
    out.atoms = std::strtol(m[4].str().c_str(), nullptr, 10);
  }
  return out;
}

struct LiggghtsReplay::Impl {
  const Scene& scene;
  std::string dir;
  nlohmann::json manifest;
  double dt_lig = 0;  // LIGGGHTS step. s
  long every = 1, settle_steps = 0;
  std::vector<std::pair<long, std::string>> dumps;  // step, file
  size_t next = 0;
  std::map<long, double> torque;
  DrumGeometry geom;
  std::vector<double> radius;  // m
  double skin = 0;             // list skin: a quarter of the smallest radius. m
  DemWalls walls;
  NeighborList pairs;
  Frame frame;

  static std::vector<double> radii(const Charge& c) {
    std::vector<double> r;
    for (const auto& p : c.particles) r.push_back(p.radius_m);
    return r;
  }
  static double extreme(const std::vector<double>& r, bool largest) {
    if (r.empty()) return 0.01;
    return largest ? *std::max_element(r.begin(), r.end()) : *std::min_element(r.begin(), r.end());
  }
  double outer() const { return geom.shell_corner_radius_m() + geom.stave_thickness_m; }

  Impl(const Scene& s, const Charge& c, const std::string& d)
      : scene(s),
        dir(d),
        manifest(read_liggghts_manifest(d)),
        geom(make_drum_geometry(s)),
        radius(radii(c)),
        skin(0.25 * extreme(radius, false)),
        walls(geom, extreme(radius, true) + skin),
        pairs(radius, skin, Eigen::Vector3d(-geom.half_length_m, -outer(), -outer()), Eigen::Vector3d(geom.half_length_m, outer(), outer())) {
    dt_lig = manifest["dt_s"].get<double>();
    every = manifest["dump_every_steps"].get<long>();
    settle_steps = manifest["settle_steps"].get<long>();
    if (manifest["particles"].get<size_t>() != c.particles.size())
      throw InputError(join_path(d, "millsim_case.json") + ": particles: " + std::to_string(manifest["particles"].get<long>()) +
                       ", but the scene builds " + std::to_string(c.particles.size()) + "; allowed: the case of this very scene");
    const fs::path dd = fs::path(d) / "dumps";
    if (std::error_code ec0; !fs::is_directory(dd, ec0)) throw InputError(dd.string() + ": missing; allowed: a case that has run (sh run.sh)");
    std::error_code ec;
    for (const auto& e : fs::directory_iterator(dd, ec)) {
      const std::string n = e.path().filename().string();
      if (n.rfind("dump.", 0) != 0 || n.size() <= 9 || n.substr(n.size() - 4) != ".txt") continue;
      const auto step = whole_integer(n.substr(5, n.size() - 9));
      if (!step || *step < 0 || n.find(' ') != std::string::npos)
        throw InputError(e.path().string() + ": unexpected dump file name; allowed: dump.<step>.txt, as the case's dump command writes them");
      dumps.emplace_back(*step, e.path().string());
    }
    std::sort(dumps.begin(), dumps.end());
    if (dumps.empty() || dumps.front().first != 0) throw InputError(dd.string() + ": no dump of step 0; allowed: a case that has run (sh run.sh)");
    for (size_t k = 0; k < dumps.size(); ++k)
      if (dumps[k].first != long(k) * every)
        throw InputError(dd.string() + ": dump of step " + std::to_string(long(k) * every) + " missing (the run stopped early?)");
    if (ec) throw InputError(dd.string() + ": cannot be listed (" + ec.message() + ")");
    const double last_t = double(dumps.back().first - settle_steps) * dt_lig, interval = double(every) * dt_lig;
    if (last_t < s.run.duration_s - 0.5 * interval)
      throw InputError(dd.string() + ": the dumps end at t = " + std::to_string(last_t) +
                       " s, before run.duration_s = " + std::to_string(s.run.duration_s) + " s; allowed: a case that ran to its end (sh run.sh)");
    torque = read_liggghts_torque(join_path(d, "torque.txt"));
    frame.props = make_props(c);
    // Every dump is read and checked before the run starts, so that a corrupt one is refused (exit 2,
    // nothing written) instead of ending the analysis half way with a partial result.
    for (size_t k = 0; k < dumps.size(); ++k) checked_dump(k);
    load(0);
  }

  /// Reads dump k and checks it against the case: the atom count, every id once, the radii.
  LiggghtsDump checked_dump(size_t k) const {
    LiggghtsDump d = read_liggghts_dump(dumps[k].second);
    const size_t n = radius.size();
    if (d.step != dumps[k].first)
      throw InputError(dumps[k].second + ": TIMESTEP " + std::to_string(d.step) + " but the file name says step " + std::to_string(dumps[k].first) +
                       "; allowed: the dumps as the case wrote them");
    if (d.id.size() != n)
      throw InputError(dumps[k].second + ": " + std::to_string(d.id.size()) + " atoms, the case has " + std::to_string(n) +
                       " (atoms lost by LIGGGHTS?); allowed: a dump of every particle");
    std::vector<char> seen(n, 0);
    for (size_t a = 0; a < n; ++a) {
      const long id = d.id[a];
      if (id < 1 || id > long(n) || seen[size_t(id - 1)])
        throw InputError(dumps[k].second + ": atom id " + std::to_string(id) +
                         (id >= 1 && id <= long(n) ? " twice" : " out of range 1.." + std::to_string(n)) +
                         "; allowed: every atom id of the case once");
      seen[size_t(id - 1)] = 1;
      const size_t i = size_t(id - 1);
      if (!(std::abs(d.radius_m[a] - radius[i]) <= 1e-5 * radius[i] + 1e-9))
        throw InputError(dumps[k].second + ": atom " + std::to_string(id) + " has radius " + std::to_string(d.radius_m[a]) +
                         " m, the scene's particle " + std::to_string(i) + " " + std::to_string(radius[i]) +
                         " m; allowed: the dumps of this scene's case");
    }
    return d;
  }

  /// Drum angle at millsim time t: the integral of the spin-up ramp. rad
  double angle_at(double t) const {
    if (t <= 0) return 0;
    const double w = scene.mill.speed_rad_s, T = scene.run.spinup_s;
    if (T <= 0) return w * t;
    return t < T ? 0.5 * w * t * t / T : w * (t - 0.5 * T);
  }

  void load(size_t k) {
    const LiggghtsDump d = checked_dump(k);
    const size_t n = radius.size();
    frame.position_m.assign(n, Eigen::Vector3d::Zero());
    frame.velocity_m_s.assign(n, Eigen::Vector3d::Zero());
    frame.omega_rad_s.assign(n, Eigen::Vector3d::Zero());
    for (size_t a = 0; a < n; ++a) {
      const size_t i = size_t(d.id[a] - 1);
      frame.position_m[i] = d.x_m[a];
      frame.velocity_m_s[i] = d.v_m_s[a];
      frame.omega_rad_s[i] = d.omega_rad_s[a];
    }
    const double interval = every * dt_lig;
    frame.step = long(k);
    frame.time_s = (dumps[k].first - settle_steps) * dt_lig;
    frame.dt_s = interval;
    frame.drum_angle_rad = angle_at(frame.time_s);
    frame.drum_speed_rad_s = k == 0 ? 0.0 : (frame.drum_angle_rad - angle_at(frame.time_s - interval)) / interval;
    const auto t = torque.find(dumps[k].first);
    frame.drum_torque_Nm = t == torque.end() ? 0.0 : t->second;
    contacts();
  }

  /// Contacts from overlaps of the positions, as the DEM engine defines a contact (overlap > 0).
  void contacts() {
    const size_t n = radius.size();
    const auto& sp = frame.props->species;
    frame.contacts.assign(n, 0);
    frame.ball_wall_contacts.assign(n, 0);
    frame.wall_contacts.clear();
    frame.max_overlap_m = frame.max_overlap_rel = 0;
    frame.max_overlap_particle = -1;
    auto deepest = [&](double ov, double rmin, int i) {
      if (ov / rmin > frame.max_overlap_rel) frame.max_overlap_rel = ov / rmin, frame.max_overlap_m = ov, frame.max_overlap_particle = i;
    };
    pairs.build(frame.position_m, 1);
    for (size_t i = 0; i < n; ++i)
      for (std::int32_t e = pairs.row_begin(int(i)); e < pairs.row_end(int(i)); ++e) {
        const size_t j = size_t(pairs.partner(e));
        const double ov = radius[i] + radius[j] - (frame.position_m[i] - frame.position_m[j]).norm();
        if (!(ov > 0)) continue;
        ++frame.contacts[i], ++frame.contacts[j];
        if (sp[j] == Species::Ball) ++frame.ball_wall_contacts[i];
        if (sp[i] == Species::Ball) ++frame.ball_wall_contacts[j];
        deepest(ov, std::min(radius[i], radius[j]), int(i));
      }
    walls.set_angle(frame.drum_angle_rad);
    WallHit hit;
    for (size_t i = 0; i < n; ++i)
      walls.near(frame.position_m[i], radius[i], [&](int w) {
        if (!walls.touch(w, frame.position_m[i], radius[i], hit)) return;
        ++frame.contacts[i], ++frame.ball_wall_contacts[i];
        WallContact c;
        c.particle = std::int32_t(i);
        c.wall = walls.kind(w);
        c.point_m = hit.point;
        c.normal = hit.normal;
        c.overlap_m = hit.overlap_m;
        frame.wall_contacts.push_back(c);
        deepest(hit.overlap_m, radius[i], int(i));
      });
  }
};

LiggghtsReplay::LiggghtsReplay(const Scene& s, const Charge& c, const std::string& dir) : impl_(std::make_unique<Impl>(s, c, dir)) {}
LiggghtsReplay::~LiggghtsReplay() = default;

void LiggghtsReplay::step() {
  Impl& m = *impl_;
  if (m.next + 1 >= m.dumps.size())
    throw RunError(m.dir + "/dumps: the dumps end at t = " + std::to_string(m.frame.time_s) + " s (the case ran " +
                   std::to_string(m.dumps.back().first) + " steps)");
  m.load(++m.next);
}

const Frame& LiggghtsReplay::frame() const { return impl_->frame; }

EngineInfo LiggghtsReplay::info() const {
  EngineInfo i;
  i.name = "liggghts";
  i.precision = "float64";
  i.threads = impl_->manifest.value("ranks", 1);
  i.dt_s = impl_->every * impl_->dt_lig;
  i.dt_rule = "the case's dump interval (" + std::to_string(impl_->every) + " LIGGGHTS steps of " + std::to_string(impl_->dt_lig) + " s)";
  const bool hertz = impl_->manifest.value("contact_law", std::string()) == "hertz_mindlin";
  i.settings = std::string(hertz ? "LIGGGHTS hertz" : "LIGGGHTS hooke/stiffness") + ", tangential history, limitForce on; " +
               impl_->manifest.value("stiffness_rule", std::string());
  return i;
}

}  // namespace millsim
