#include "liggghts/liggghts_case.h"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <sstream>

#include "engine/dem/dem_contact_model.h"
#include "engine/drum_geometry.h"
#include "engine/drum_mesh.h"
#include "engine/engine.h"
#include "io/json_input.h"
#include "scene/automatic_values.h"
#include "util/error.h"
#include "util/output.h"

namespace millsim {
namespace {

std::string g(double v) {
  char b[40];
  std::snprintf(b, sizeof b, "%.10g", v);
  return b;
}

// LIGGGHTS atom types: 1 ball, 2 coal, 3 shell and lifters, 4 end walls.
constexpr int kTypes = 4;
int type_of(Species s) { return s == Species::Ball ? 1 : 2; }

/// The pair type of LIGGGHTS types i, j (1-based). Wall-wall pairs never meet; they take the ball's values.
PairType pair_of_types(int i, int j) {
  if (i > j) std::swap(i, j);
  if (j <= 2) return particle_pair(i == 1 ? Species::Ball : Species::Coal, j == 1 ? Species::Ball : Species::Coal);
  const Species s = i == 2 ? Species::Coal : Species::Ball;
  return wall_pair(s, j == 3 ? WallKind::Shell : WallKind::EndWall);
}

/// A peratomtypepair property: the value of every type pair, row by row.
std::string matrix(const std::string& id, const std::string& name, const ContactTable& t, const std::function<double(const ContactLaw&)>& value) {
  std::ostringstream o;
  o << "fix " << id << " all property/global " << name << " peratomtypepair " << kTypes;
  for (int i = 1; i <= kTypes; ++i) {
    o << " &\n   ";
    for (int j = 1; j <= kTypes; ++j) o << " " << g(value(t[pair_of_types(i, j)]));
  }
  return o.str() + "\n";
}

/// The case's clock: the DEM engine's step, the dump interval in steps, and settling and rotation in whole
/// dump intervals (so that every dump and torque row falls on a step).
LiggghtsCaseInfo case_clock(const Scene& s, const Charge& c, double dt, const LiggghtsCaseOptions& opt) {
  const double every = opt.dump_every_s > 0 ? opt.dump_every_s : s.outputs.timeseries_every_s;
  LiggghtsCaseInfo info;
  info.dt_s = dt;
  info.dump_every_steps = std::max(1L, std::lround(every / dt));
  const long settle_dumps = std::lround(-s.start_time_s() / (info.dump_every_steps * dt));
  const long run_dumps = std::lround(s.run.duration_s / (info.dump_every_steps * dt));
  info.settle_steps = settle_dumps * info.dump_every_steps;
  info.total_steps = (settle_dumps + run_dumps) * info.dump_every_steps;
  info.dumps = settle_dumps + run_dumps + 1;
  info.particles = int(c.particles.size());
  return info;
}

/// The LIGGGHTS names of the drum's meshes: shell, liner (when the drum has lifters), ends.
std::vector<std::string> mesh_names(const DrumMesh& mesh) {
  std::vector<std::string> meshes = {"shell"};
  if (!mesh.lifters.empty()) meshes.push_back("liner");
  meshes.push_back("ends");
  return meshes;
}

/// particles.data: millsim's charge, one atom per particle, in a box that holds the drum with its end walls
/// at every angle.
void write_particles_data(const std::string& path, const Scene& s, const Charge& c, const DrumGeometry& geom) {
  const double rho = geom.shell_corner_radius_m() + geom.stave_thickness_m + 0.02, hx = geom.half_length_m + 0.02;
  AtomicFile f(path);
  f << "LIGGGHTS data file written by millsim for scene " << s.name << " (atom-ID atom-type diameter density x y z)\n\n"
    << c.particles.size() << " atoms\n"
    << kTypes << " atom types\n\n"
    << g(-hx) << " " << g(hx) << " xlo xhi\n"
    << g(-rho) << " " << g(rho) << " ylo yhi\n"
    << g(-rho) << " " << g(rho) << " zlo zhi\n\nAtoms\n\n";
  char buf[256];
  for (size_t i = 0; i < c.particles.size(); ++i) {
    const Particle& p = c.particles[i];
    const double density = p.mass_kg / (4.0 / 3.0 * M_PI * p.radius_m * p.radius_m * p.radius_m);  // the particle's own mass exactly
    std::snprintf(buf, sizeof buf, "%zu %d %.12g %.12g %.12g %.12g %.12g\n", i + 1, type_of(p.species), 2 * p.radius_m, density, p.position_m.x(),
                  p.position_m.y(), p.position_m.z());
    f << buf;
  }
  f.commit();
}

/// LIGGGHTS' restitution for millsim's Hertz-Mindlin damping factor alpha: LIGGGHTS' hertz model damps with
/// gamma_n = 2 sqrt(5/6) beta sqrt(S_n m*), S_n = 2 E* sqrt(R* delta), beta = ln e / sqrt(ln^2 e + pi^2), which is
/// millsim's alpha sqrt(m* K_n) delta^(1/4) (K_n = 4/3 E* sqrt(R*)) for beta = alpha / sqrt(5). Its own e would
/// give another alpha, since LIGGGHTS takes beta from the linear oscillator's formula. 1
double liggghts_restitution(double alpha) {
  const double beta = alpha / std::sqrt(5.0);
  if (beta >= 1) return 0.0;
  return std::exp(-M_PI * beta / std::sqrt(1 - beta * beta));
}

/// The materials of LIGGGHTS types 1-4: ball, coal, liner (shell and lifters), liner (end walls).
const MaterialSpec& material_of_type(const Scene& s, int type) { return type == 1 ? s.materials.ball : type == 2 ? s.materials.coal : s.materials.liner; }

/// A peratomtype property: the value of every type.
std::string per_type(const std::string& id, const std::string& name, const Scene& s, double (*value)(const MaterialSpec&)) {
  std::ostringstream o;
  o << "fix " << id << " all property/global " << name << " peratomtype";
  for (int i = 1; i <= kTypes; ++i) o << " " << g(value(material_of_type(s, i)));
  return o.str() + "\n";
}

/// The comment block at the head of in.mill: the frame, the clock, the charge and how millsim's contact law
/// maps onto LIGGGHTS' (per pair type).
std::string script_header(const Scene& s, const Charge& c, const ContactTable& table, const LiggghtsCaseInfo& info, const std::string& rule) {
  const double settle = info.settle_steps * info.dt_s;  // LIGGGHTS time at which the drum starts. s
  const bool hertz = table.law[0].force_law == DemForceLaw::HertzMindlin;
  std::ostringstream in;
  in << "# LIGGGHTS 3.8 input written by millsim " << MILLSIM_VERSION << " for scene '" << s.name << "' (" << s.title << ")\n"
     << "# Run: sh run.sh (mpirun -np N liggghts -in in.mill); then: millsim analyse liggghts <this directory> --out OUT\n#\n"
     << "# Frame (millsim scene.h): x is the mill axis, z up, gravity -z; the drum turns about -x; t = 0 when it starts.\n"
     << "# LIGGGHTS time = millsim time + " << g(settle) << " s (settling with the drum at rest first).\n"
     << "# Charge: millsim's particles (seed " << s.run.seed << "), " << c.report.balls << " balls (type 1) and " << c.report.coal
     << " coal (type 2); walls: shell and lifters type 3, end walls type 4.\n#\n";
  if (hertz) {
    in << "# Contact law: millsim's Hertz-Mindlin (src/engine/dem/dem_contact_model.h) as LIGGGHTS 'hertz' with limitForce on (no\n"
       << "# attraction) and tangential history, exactly: youngsModulus and poissonsRatio per type from [materials] (types 3 and 4:\n"
       << "# the liner), so E*, G*, R* and the stiffnesses 4/3 E* sqrt(R*) sqrt(delta), 8 G* sqrt(R* delta) are millsim's; damping:\n"
       << "# LIGGGHTS' gamma_n = 2 sqrt(5/6) beta sqrt(2 E* sqrt(R* delta) m*) is millsim's alpha sqrt(m* K_n) delta^(1/4) for\n"
       << "# beta = alpha / sqrt(5), so coefficientRestitution is the e whose LIGGGHTS beta is that (not the scene's e, which\n"
       << "# millsim's alpha gives exactly); gamma_t = sqrt(S_t / S_n) gamma_n in both. Per pair type:\n";
    for (int i = 0; i < kPairTypeCount; ++i) {
      const ContactLaw& L = table.law[size_t(i)];
      in << "#   " << pair_type_name(PairType(i)) << ": E* " << g(L.effective_modulus_Pa) << " Pa, e " << g(L.restitution) << ", alpha "
         << g(L.damping_factor) << ", LIGGGHTS e " << g(liggghts_restitution(L.damping_factor)) << ", friction " << g(L.friction) << "\n";
    }
  } else {
    in << "# Contact law: millsim's linear spring-dashpot (src/engine/dem/dem_contact_model.h) as LIGGGHTS 'hooke/stiffness' with\n"
       << "# limitForce on (no attraction) and tangential history. Per pair type (millsim: " << table.stiffness_rule << "):\n"
       << "#   kn = k_n, kt = k_t = engine.dem.tangential_ratio k_n of mean-mass partners (with stiffness = \"modulus\" millsim's k_n\n"
       << "#   follows each contact's radii: here one value per pair type, that of the species' mean-mass particles; smaller or\n"
       << "#   larger partners are softer or stiffer in millsim), coefficientFriction = the scene's friction;\n"
       << "#   damping: LIGGGHTS multiplies gamman by the contact's effective mass m*, millsim uses c_n = 2 gamma sqrt(m* k_n) with the\n"
       << "#   damping ratio gamma of the pair's restitution (clamped oscillator); gamman = 2 gamma sqrt(k_n / m*_ref) makes both equal\n"
       << "#   for a contact of mean-mass partners (m*_ref); lighter or heavier pairs get a restitution a little above or below;\n"
       << "#   gammat = (c_t / c_n) gamman with c_t / c_n = sqrt(2/7 k_t / k_n).\n";
    for (int i = 0; i < kPairTypeCount; ++i) {
      const ContactLaw& L = table.law[size_t(i)];
      in << "#   " << pair_type_name(PairType(i)) << ": k_n " << g(L.ref_kn) << " N/m, e " << g(L.restitution) << ", gamma " << g(L.gamma)
         << ", m*_ref " << g(L.ref_mass_kg) << " kg, contact time " << g(L.duration_s(L.ref_mass_kg, L.ref_kn, 1.0)) << " s, friction "
         << g(L.friction) << "\n";
    }
  }
  in << "# Time step " << g(info.dt_s) << " s (" << rule << ").\n\n";
  return in.str();
}

/// in.mill: the header, then the particles and neighbour settings, the contact matrices, the walls turning
/// with the spin-up ramp, the torque average, the dumps and the run.
std::string input_script(const Scene& s, const Charge& c, const ContactTable& table, const DrumGeometry& geom, const DrumMesh& mesh,
                         const LiggghtsCaseInfo& info, const std::string& rule) {
  const double dt = info.dt_s;
  const double settle = info.settle_steps * dt;  // LIGGGHTS time at which the drum starts. s
  const bool hertz = table.law[0].force_law == DemForceLaw::HertzMindlin;
  bool rolling = false;
  for (const auto& L : table.law) rolling = rolling || L.rolling_m > 0;
  const double r_mean = 0.25 * (s.balls.smallest_diameter_m() + s.balls.largest_diameter_m());
  double r_min = std::numeric_limits<double>::infinity();
  for (const auto& p : c.particles) r_min = std::min(r_min, p.radius_m);
  const double skin = liggghts_skin_m(s, r_min);
  // Ranks along the axis when the slice is at least 20 ball diameters long: the default split of a slice
  // (across it, 1 x 1 x 2) left one rank under the bed: 16 000 balls ran slower on 2 ranks than on 1, while
  // 64 000 balls split along the axis ran faster on 2 (docs/liggghts.md, the cost table).
  const bool long_mill = 2 * geom.half_length_m >= 20 * s.balls.largest_diameter_m();
  const std::vector<std::string> meshes = mesh_names(mesh);

  std::ostringstream in;
  in << script_header(s, c, table, info, rule)
     << "atom_style granular\natom_modify map array\nboundary f f f\nnewton off\ncommunicate single vel yes\nunits si\n"
     << (long_mill ? "processors * 1 1\n" : "") << "read_data particles.data\n"
     << "neighbor " << g(skin) << " bin\nneigh_modify delay 0\n\n";
  if (hertz) {
    in << per_type("m1", "youngsModulus", s, [](const MaterialSpec& m) { return m.youngs_modulus_Pa; })
       << per_type("m2", "poissonsRatio", s, [](const MaterialSpec& m) { return m.poisson_ratio; })
       << matrix("m3", "coefficientRestitution", table, [](const ContactLaw& L) { return liggghts_restitution(L.damping_factor); })
       << matrix("m5", "coefficientFriction", table, [](const ContactLaw& L) { return L.friction; });
  } else {
    in << matrix("m1", "kn", table, [](const ContactLaw& L) { return L.ref_kn; })
       << matrix("m2", "kt", table, [](const ContactLaw& L) { return L.kt_coeff / L.kn_coeff * L.ref_kn; })
       << matrix("m3", "gamman", table, [](const ContactLaw& L) { return 2 * L.gamma * std::sqrt(L.ref_kn / L.ref_mass_kg); })
       << matrix("m4", "gammat", table, [](const ContactLaw& L) { return L.ct_over_cn * 2 * L.gamma * std::sqrt(L.ref_kn / L.ref_mass_kg); })
       << matrix("m5", "coefficientFriction", table, [](const ContactLaw& L) { return L.friction; });
  }
  // The wall fix takes the model keywords after its mesh list, the pair style after the models.
  const std::string wall_model = std::string(hertz ? "model hertz tangential history" : "model hooke/stiffness tangential history") +
                                 (rolling ? " rolling_friction cdt" : "");
  const std::string model = wall_model + " limitForce on";
  if (rolling) {
    in << "# rolling friction: millsim's lever arm mu_r (m) as LIGGGHTS' coefficient mu_r / r with r the mean ball radius " << g(r_mean) << " m\n";
    in << matrix("m6", "coefficientRollingFriction", table, [&](const ContactLaw& L) { return L.rolling_m / r_mean; });
  }
  in << "\npair_style gran " << model << "\npair_coeff * *\ntimestep " << g(dt) << "\n"
     << "fix gravi all gravity " << g(s.run.gravity_m_s2) << " vector 0.0 0.0 -1.0\n\n"
     << "fix shell all mesh/surface/stress file meshes/shell.stl type 3 reference_point 0. 0. 0.\n";
  if (!mesh.lifters.empty()) in << "fix liner all mesh/surface/stress file meshes/liner.stl type 3 reference_point 0. 0. 0.\n";
  in << "fix ends all mesh/surface/stress file meshes/end_walls.stl type 4 reference_point 0. 0. 0.\n"
     << "fix walls all wall/gran " << wall_model << " mesh n_meshes " << meshes.size() << " meshes";
  for (const auto& m : meshes) in << " " << m;
  in << " limitForce on\n\n# Drum speed: 0 while settling, then a linear ramp over run.spinup_s = " << g(s.run.spinup_s) << " s to "
     << g(s.mill.speed_rad_s) << " rad/s.\n"
     << "# (min and max through abs: this LIGGGHTS has no min()/max() in equal-style formulas)\n"
     << "variable ramp equal (step*" << g(dt) << "-" << g(settle) << ")/" << g(std::max(s.run.spinup_s, 1e-12)) << "\n"
     << "variable ramp1 equal 0.5*(1.0+v_ramp-abs(1.0-v_ramp))\n"
     << "variable omega equal " << g(s.mill.speed_rad_s) << "*0.5*(v_ramp1+abs(v_ramp1))\n";
  for (const auto& m : meshes)
    in << "fix turn_" << m << " all move/mesh mesh " << m << " rotate/variable origin 0. 0. 0. axis -1. 0. 0. omega v_omega\n";
  in << "fix integr all nve/sphere\n\n"
     << "# Torque of the charge on the drum about +x (opposing the rotation when positive): mean over each dump interval.\n"
     << "variable torque equal ";
  for (size_t k = 0; k < meshes.size(); ++k) in << (k ? "+" : "") << "f_" << meshes[k] << "[4]";
  in << "\nfix torque all ave/time 1 " << info.dump_every_steps << " " << info.dump_every_steps << " v_torque file torque.txt\n"
     << "dump frames all custom " << info.dump_every_steps << " dumps/dump.*.txt id type radius mass x y z vx vy vz omegax omegay omegaz\n"
     << "dump_modify frames sort id\n"
     << "thermo_style custom step atoms ke v_omega v_torque cpu\nthermo " << info.dump_every_steps * 10 << "\nthermo_modify lost error norm no\n\n"
     << "run " << info.total_steps << "\n";
  return in.str();
}

/// run.sh: mpirun on NP ranks (default `ranks`), as root too.
std::string run_script(int ranks) {
  std::ostringstream sh;
  sh << "#!/bin/sh\n# Runs this LIGGGHTS case on NP MPI ranks (default " << ranks << "); then: millsim analyse liggghts <this directory> --out OUT\n"
     << "set -e\ncd \"$(dirname \"$0\")\"\nmkdir -p dumps\nrm -f dumps/dump.*.txt torque.txt\nNP=${NP:-" << ranks << "}\n"
     << "FLAGS=\"\"\nif [ \"$(id -u)\" = 0 ]; then FLAGS=--allow-run-as-root; fi\n"
     << "exec mpirun $FLAGS -np \"$NP\" liggghts -in in.mill -log log.liggghts -echo none \"$@\"\n";
  return sh.str();
}

/// millsim_case.json: what millsim analyse liggghts needs to read the case back.
nlohmann::json case_manifest(const Scene& s, const Charge& c, const ContactTable& table, const DrumMesh& mesh, const LiggghtsCaseInfo& info,
                             const std::string& rule, int ranks) {
  nlohmann::json m;
  m["millsim_version"] = MILLSIM_VERSION;
  m["scene_name"] = s.name;
  m["resolved_scene_toml"] = s.resolved_toml;
  m["dt_s"] = info.dt_s;
  m["dt_rule"] = rule;
  m["settle_steps"] = info.settle_steps;
  m["total_steps"] = info.total_steps;
  m["dump_every_steps"] = info.dump_every_steps;
  m["dumps"] = info.dumps;
  m["particles"] = info.particles;
  m["balls"] = c.report.balls;
  m["coal"] = c.report.coal;
  m["ranks"] = ranks;
  m["meshes"] = mesh_names(mesh);
  m["stiffness_rule"] = table.stiffness_rule;
  m["contact_law"] = std::string(enum_name(s.engine.dem.contact_law));
  return m;
}

}  // namespace

LiggghtsCaseInfo write_liggghts_case(const Scene& s, const Charge& c, const std::string& dir, const LiggghtsCaseOptions& opt) {
  if (s.engine.kind != EngineKind::Dem)
    throw InputError(s.where("engine.kind") + ": engine.kind: '" + engine_kind_name(s.engine.kind) +
                     "': a LIGGGHTS case is written for the spring-dashpot engine; allowed: dem");
  if (c.turning)
    throw InputError(s.where("run.bed") + ": run.bed: " + s.run.bed + ": a frame of a turning charge (t = " + std::to_string(c.turning->time_s) +
                     " s); a LIGGGHTS case starts with the drum at rest; allowed: a settled bed (outputs.settled_bed) or none");
  const EngineStep step = check_engine(s, c);
  const ContactTable table = make_contact_table(s, c);
  LiggghtsCaseInfo info = case_clock(s, c, step.dt_s, opt);
  if (opt.ranks < 1) throw InputError("--np: must be >= 1");

  make_output_dir(dir);
  make_output_dir(join_path(dir, "meshes"));
  const DrumGeometry geom = make_drum_geometry(s);
  const DrumMesh mesh = make_drum_mesh(geom);
  write_stl(join_path(dir, "meshes/shell.stl"), "shell", mesh.shell);
  if (!mesh.lifters.empty()) write_stl(join_path(dir, "meshes/liner.stl"), "liner", mesh.lifters);
  write_stl(join_path(dir, "meshes/end_walls.stl"), "end_walls", mesh.end_walls);
  write_particles_data(join_path(dir, "particles.data"), s, c, geom);
  write_file_atomic(join_path(dir, "in.mill"), input_script(s, c, table, geom, mesh, info, step.dt_rule));
  write_file_atomic(join_path(dir, "run.sh"), run_script(opt.ranks));
  std::filesystem::permissions(join_path(dir, "run.sh"),
                               std::filesystem::perms::owner_exec | std::filesystem::perms::group_exec | std::filesystem::perms::others_exec,
                               std::filesystem::perm_options::add);
  info.manifest = case_manifest(s, c, table, mesh, info, step.dt_rule, opt.ranks);
  write_file_atomic(join_path(dir, "millsim_case.json"), info.manifest.dump(2) + "\n");
  return info;
}

nlohmann::json read_liggghts_manifest(const std::string& dir) {
  const std::string p = join_path(dir, "millsim_case.json");
  nlohmann::json j = read_json_file(p, "a directory written by millsim export liggghts");
  // Every field the replay and analyse read, with its type, so that none throws later.
  const JsonField m(j, p);
  m.object();
  m.at("resolved_scene_toml").string();
  m.at("scene_name").string();
  const double dt = m.at("dt_s").number();
  if (!(dt > 0 && dt < 1)) m.at("dt_s").fail(std::to_string(dt) + " s is not a LIGGGHTS step", "0 < dt_s < 1 s");
  m.at("settle_steps").count(std::uint64_t(1) << 40);
  m.at("total_steps").count(std::uint64_t(1) << 40);
  if (m.at("dump_every_steps").count(std::uint64_t(1) << 40) == 0) m.at("dump_every_steps").fail("0", "a dump interval >= 1 step");
  m.at("particles").count(std::uint64_t(1) << 31);
  if (m.has("ranks")) m.at("ranks").integer(1, 1 << 20);
  if (m.has("stiffness_rule")) m.at("stiffness_rule").string();
  if (m.has("contact_law")) m.at("contact_law").string();
  return j;
}

}  // namespace millsim
