#include "scene/scene.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>

#include "scene/scene_size.h"
#include "scene/static_bed.h"
#include "util/error.h"

namespace millsim {

double MillSpec::critical_speed_rad_s(double g) const { return std::sqrt(g / radius_m); }
double MillSpec::volume_m3() const { return std::numbers::pi * radius_m * radius_m * length_m; }

double BallSpec::largest_diameter_m() const {
  if (!use_classes) return diameter_max_m;
  double d = 0;
  for (const auto& c : classes) d = std::max(d, c.diameter_m);
  return d;
}

double BallSpec::smallest_diameter_m() const {
  if (!use_classes) return diameter_min_m;
  double d = classes.empty() ? 0.0 : classes.front().diameter_m;
  for (const auto& c : classes) d = std::min(d, c.diameter_m);
  return d;
}

double BallSpec::bulk_volume_m3() const { return load_kg / (density_kg_m3 * (1.0 - bed_porosity)); }

double Scene::speed_fraction_critical() const {
  return mill.speed_rad_s / mill.critical_speed_rad_s(run.gravity_m_s2);
}

std::string Scene::where(const std::string& key) const {
  auto it = key_locations.find(key);
  if (it != key_locations.end()) return it->second;
  if (source_path.empty() && name.empty()) return "<scene>";
  return (source_path.empty() ? name : source_path) + " (default value)";
}

const char* pair_type_name(PairType t) {
  switch (t) {
    case PairType::BallBall: return "ball_ball";
    case PairType::BallCoal: return "ball_coal";
    case PairType::CoalCoal: return "coal_coal";
    case PairType::BallWall: return "ball_wall";
    case PairType::CoalWall: return "coal_wall";
    case PairType::BallEnd: return "ball_end";
    case PairType::CoalEnd: return "coal_end";
  }
  return "?";
}

PairType particle_pair(Species a, Species b) {
  if (a == Species::Ball && b == Species::Ball) return PairType::BallBall;
  if (a == Species::Coal && b == Species::Coal) return PairType::CoalCoal;
  return PairType::BallCoal;
}

PairType wall_pair(Species s, WallKind w) {
  if (w == WallKind::Shell) return s == Species::Ball ? PairType::BallWall : PairType::CoalWall;
  return s == Species::Ball ? PairType::BallEnd : PairType::CoalEnd;
}

const char* engine_kind_name(EngineKind k) { return k == EngineKind::Bullet ? "bullet" : "dem"; }

Scene default_scene() {
  Scene s;
  s.name = "default";
  return s;
}

namespace {

/// Collects the first violation with its location and throws it.
struct Checker {
  const KeyLocator& where;
  void fail(const std::string& key, const std::string& what) const {
    std::string loc = where ? where(key) : std::string("<scene>");
    throw InputError(loc + ": " + key + ": " + what);
  }
  static std::string num(double v) {
    std::ostringstream o;
    o.precision(6);
    o << v;
    return o.str();
  }
  void positive(const std::string& key, double v, const char* unit) const {
    if (!(v > 0) || !std::isfinite(v))
      fail(key, num(v) + " " + unit + " is not allowed; allowed: a finite value > 0 " + unit);
  }
  void at_least(const std::string& key, double v, double lo, const char* unit) const {
    if (!(v >= lo) || !std::isfinite(v))
      fail(key, num(v) + " " + unit + " is not allowed; allowed: >= " + num(lo) + " " + unit);
  }
  void range(const std::string& key, double v, double lo, double hi, const char* unit, bool hi_open = false) const {
    bool ok = std::isfinite(v) && v >= lo && (hi_open ? v < hi : v <= hi);
    if (!ok)
      fail(key, num(v) + " " + unit + " is out of range; allowed: " + num(lo) + " <= value " + (hi_open ? "< " : "<= ") +
                    num(hi) + " " + unit);
  }
};

}  // namespace

void validate_scene(const Scene& s, const KeyLocator& where) {
  Checker c{where};
  const auto& m = s.mill;
  // Gravity first: a fraction of critical speed is turned into rad/s with it, so a bad g would be blamed
  // on the mill speed.
  c.range("run.gravity_m_s2", s.run.gravity_m_s2, 0.0, 1000.0, "m/s^2");
  c.positive("mill.radius_m", m.radius_m, "m");
  c.range("mill.radius_m", m.radius_m, 1e-3, kMaxMillRadius_m, "m");
  c.positive("mill.length_m", m.length_m, "m");
  if (!(m.speed_rad_s > 0) || !std::isfinite(m.speed_rad_s))
    c.fail("mill.speed_rpm", Checker::num(m.speed_rad_s * 30 / std::numbers::pi) +
                                 " r/min is not allowed; allowed: a mill speed > 0 (speed_rpm or speed_frac_critical)");
  c.range("mill.shell_staves", m.shell_staves, 8, kMaxStaves, "staves");
  c.positive("mill.stave_thickness_m", m.stave_thickness_m, "m");
  c.range("mill.liner.lifters", m.liner.lifters, 0, kMaxLifters, "bars");
  if (m.liner.lifters > 0) {
    c.range("mill.liner.lifter_height_m", m.liner.lifter_height_m, 1e-4, 0.25 * m.radius_m, "m");
    c.positive("mill.liner.lifter_width_m", m.liner.lifter_width_m, "m");
    const double circumference = 2 * std::numbers::pi * m.radius_m;
    if (m.liner.lifters * m.liner.lifter_width_m > 0.8 * circumference)
      c.fail("mill.liner.lifter_width_m", "lifters * width = " + Checker::num(m.liner.lifters * m.liner.lifter_width_m) +
                                              " m covers more than 80 % of the shell; allowed: width <= " +
                                              Checker::num(0.8 * circumference / m.liner.lifters) + " m");
  }

  const auto& b = s.balls;
  c.positive("charge.ball_load_kg", b.load_kg, "kg");
  c.positive("charge.ball_density_kg_m3", b.density_kg_m3, "kg/m^3");
  c.range("charge.ball_bed_porosity", b.bed_porosity, 0.0, 0.9, "", false);
  if (b.use_classes) {
    if (b.classes.empty()) c.fail("charge.ball_classes", "no classes given; allowed: one or more {diameter_m, mass_fraction}");
    for (size_t i = 0; i < b.classes.size(); ++i) {
      const std::string k = "charge.ball_classes[" + std::to_string(i) + "]";
      c.positive(k + ".diameter_m", b.classes[i].diameter_m, "m");
      c.positive(k + ".mass_fraction", b.classes[i].mass_fraction, "");
    }
    double sum = 0;
    for (const auto& bc : b.classes) sum += bc.mass_fraction;
    if (std::abs(sum - 1.0) > 1e-6)
      c.fail("charge.ball_classes", "the mass fractions sum to " + Checker::num(sum) + "; allowed: fractions that sum to 1 (within 1e-6)");
  } else {
    c.positive("charge.ball_diameter_min_m", b.diameter_min_m, "m");
    if (!(b.diameter_max_m >= b.diameter_min_m) || !std::isfinite(b.diameter_max_m))
      c.fail("charge.ball_diameter_max_m", Checker::num(b.diameter_max_m) + " m is below ball_diameter_min_m (" +
                                               Checker::num(b.diameter_min_m) + " m); allowed: a maximum diameter >= the minimum, " +
                                               Checker::num(b.diameter_min_m) + " m");
  }
  if (b.largest_diameter_m() > 0.25 * m.radius_m)
    c.fail(b.use_classes ? "charge.ball_classes" : "charge.ball_diameter_max_m",
           "a ball of " + Checker::num(b.largest_diameter_m()) + " m is too large for a mill of radius " +
               Checker::num(m.radius_m) + " m; allowed: diameter <= R/4 = " + Checker::num(0.25 * m.radius_m) + " m");

  if (s.coal.present) {
    c.at_least("charge.coal.fill_pct", 100 * s.coal.fill_fraction, 0.0, "%");
    c.positive("charge.coal.radius_m", s.coal.radius_m, "m");
    c.positive("charge.coal.density_kg_m3", s.coal.density_kg_m3, "kg/m^3");
    c.range("charge.coal.bed_porosity", s.coal.bed_porosity, 0.0, 0.9, "");
    if (s.coal.radius_m > 0.25 * m.radius_m)
      c.fail("charge.coal.radius_m", "coal of radius " + Checker::num(s.coal.radius_m) + " m is too large for a mill of radius " +
                                         Checker::num(m.radius_m) + " m; allowed: radius <= R/4 = " + Checker::num(0.25 * m.radius_m) + " m");
  }

  // The static bed must stay below the mill axis (the theory and the charge builder assume it).
  if (b.bulk_volume_m3() > 0.5 * m.volume_m3())
    c.fail("charge.ball_load_kg", Checker::num(b.load_kg) + " kg of balls fill " +
                                      Checker::num(100 * b.bulk_volume_m3() / m.volume_m3()) +
                                      " % of the mill, above its axis; allowed: a load whose bed stays below the axis (<= " +
                                      Checker::num(0.5 * m.volume_m3() * b.density_kg_m3 * (1 - b.bed_porosity)) + " kg)");
  if (s.coal.present) {
    const StaticBed bed = static_bed_at_fill(s, s.coal.fill_fraction);
    if (bed.surface_z_m > 0)
      c.fail("charge.coal.fill_pct", Checker::num(100 * s.coal.fill_fraction) + " % puts the static bed surface at z = " +
                                         Checker::num(bed.surface_z_m) + " m, above the mill axis; allowed: 0 <= fill_pct <= " +
                                         Checker::num(100 * max_fill_below_axis(s)) + " %");
  }

  for (int i = 0; i < kPairTypeCount; ++i) {
    const std::string k = std::string("contact.") + pair_type_name(static_cast<PairType>(i));
    const auto& p = s.contact.pairs[i];
    c.range(k + ".friction", p.friction, 0.0, 1000.0, "");
    c.range(k + ".restitution", p.restitution, 0.0, 1.0, "");
    c.range(k + ".rolling_friction_m", p.rolling_friction_m, 0.0, 10.0, "m");
  }

  const auto& e = s.engine;
  c.at_least("engine.dt_s", e.dt_s, 0.0, "s (0 = automatic)");
  if (e.dt_s > 0.05) c.fail("engine.dt_s", Checker::num(e.dt_s) + " s is far too large; allowed: 0 (automatic) or <= 0.05 s");
  c.range("engine.bullet.solver_iterations", e.bullet.solver_iterations, 0, 10000, "(0 = automatic)");
  c.range("engine.bullet.split_penetration_threshold_m", e.bullet.split_penetration_threshold_m, -1.0, 0.0, "m");
  c.at_least("engine.bullet.restitution_velocity_threshold_m_s", e.bullet.restitution_velocity_threshold_m_s, 0.0, "m/s");
  c.range("engine.bullet.contact_breaking_threshold_m", e.bullet.contact_breaking_threshold_m, 0.0, 0.1, "m");
  c.range("engine.bullet.dbvt_margin_m", e.bullet.dbvt_margin_m, 0.0, 0.1, "m");
  c.range("engine.bullet.erp", e.bullet.erp, 0.0, 1.0, "");
  c.range("engine.bullet.split_turn_erp", e.bullet.split_turn_erp, 0.0, 1.0, "");
  c.range("engine.bullet.linear_slop_m", e.bullet.linear_slop_m, 0.0, 0.01, "m");
  c.range("engine.bullet.friction_directions", e.bullet.friction_directions, 1, 2, "");
  c.range("engine.bullet.shell_segments", e.bullet.shell_segments, 1, std::max(1, m.shell_staves), "");
  c.positive("engine.dem.contact_time_s", e.dem.contact_time_s, "s");
  c.at_least("engine.dem.stiffness_N_m", e.dem.stiffness_N_m, 0.0, "N/m (0 = from contact_time_s)");
  c.range("engine.dem.tangential_ratio", e.dem.tangential_ratio, 0.0, 1.0, "");
  c.range("engine.dem.dt_fraction", e.dem.dt_fraction, 1e-4, 0.5, "");
  c.range("engine.dem.threads", e.dem.threads, 0, 256, "");
  c.range("engine.dem.skin_m", e.dem.skin_m, 0.0, 0.5 * m.radius_m, "m");

  const auto& r = s.run;
  c.positive("run.slice_length_m", r.slice_length_m, "m");
  const double d_max = std::max(b.largest_diameter_m(), s.coal.present ? 2 * s.coal.radius_m : 0.0);
  if (r.slice_length_m < 1.5 * d_max)
    c.fail("run.slice_length_m", Checker::num(r.slice_length_m) + " m is too thin for the largest particle (" +
                                     Checker::num(d_max) + " m); allowed: >= 1.5 x its diameter = " + Checker::num(1.5 * d_max) + " m");
  if (r.slice_length_m > m.length_m)
    c.fail("run.slice_length_m", Checker::num(r.slice_length_m) + " m is longer than the mill (" + Checker::num(m.length_m) +
                                     " m); allowed: <= mill.length_m");
  c.at_least("run.settle_s", r.settle_s, 0.0, "s");
  c.at_least("run.duration_s", r.duration_s, 0.0, "s");
  c.range("run.startup_s", r.startup_s, 0.0, r.duration_s, "s");
  if (!(r.spinup_s >= 0 && r.spinup_s <= r.startup_s))
    c.fail("run.spinup_s", Checker::num(r.spinup_s) + " s is out of range; allowed: 0 <= value <= run.startup_s = " + Checker::num(r.startup_s) +
                               " s (statistics start after the spin-up; set run.spinup_s too, e.g. both 0)");
  c.range("run.max_overlap_rel", r.max_overlap_rel, 1e-3, 1.0, "");
  c.range("run.max_particles", r.max_particles, 1.0, 1e9, "particles");
  c.range("run.max_steps", r.max_steps, 1.0, 1e13, "steps");

  const auto& o = s.outputs;
  c.positive("outputs.timeseries_every_s", o.timeseries_every_s, "s");
  c.at_least("outputs.frames_every_s", o.frames_every_s, 0.0, "s (0 = no frames)");
  if (o.snapshots.enabled) {
    c.positive("outputs.snapshots.every_s", o.snapshots.every_s, "s");
    c.range("outputs.snapshots.width_px", o.snapshots.width_px, 16, 8192, "px");
    c.range("outputs.snapshots.height_px", o.snapshots.height_px, 16, 8192, "px");
    if (o.snapshots.color != "species" && o.snapshots.color != "speed")
      c.fail("outputs.snapshots.color", "'" + o.snapshots.color + "' is not a colouring; allowed: \"species\" or \"speed\"");
    c.at_least("outputs.snapshots.slab_m", o.snapshots.slab_m, 0.0, "m (0 = all particles)");
  }

  // The work the scene implies, before anything is built.
  const SceneSize size = estimate_scene_size(s);
  if (!(size.particles() <= r.max_particles)) {
    const bool coal_most = size.coal > size.balls;
    c.fail(coal_most ? "charge.coal.radius_m" : b.use_classes ? "charge.ball_classes" : "charge.ball_diameter_min_m",
           "the scene implies about " + Checker::num(size.particles()) + " particles (" + Checker::num(size.balls) + " balls, " +
               Checker::num(size.coal) + " coal) and about " + Checker::num(size.memory_bytes(e.kind) / 1e9) + " GB of memory with the " +
               engine_kind_name(e.kind) + " engine; allowed: at most run.max_particles = " + Checker::num(r.max_particles) +
               " particles (raise run.max_particles if you mean it)");
  }
  if (!(size.lattice_sites <= kLatticeSitesPerParticle * r.max_particles))
    c.fail("mill.radius_m", "the charge builder's initial packing would scan about " + Checker::num(size.lattice_sites) +
                                " lattice sites in a mill of radius " + Checker::num(m.radius_m) + " m; allowed: at most " +
                                Checker::num(kLatticeSitesPerParticle) + " x run.max_particles = " +
                                Checker::num(kLatticeSitesPerParticle * r.max_particles) + " (a smaller mill or larger particles)");
}

}  // namespace millsim
