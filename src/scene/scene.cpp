#include "scene/scene.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>

#include "scene/automatic_values.h"
#include "scene/scene_schema.h"
#include "scene/scene_size.h"
#include "scene/static_bed.h"
#include "util/error.h"

namespace millsim {

double MillSpec::critical_speed_rad_s(double g) const { return std::sqrt(g / radius_m); }
double MillSpec::volume_m3() const { return std::numbers::pi * radius_m * radius_m * length_m; }

double BallSpec::largest_diameter_m() const {
  if (!size_table.empty()) return size_table.back().diameter_m;
  if (!use_classes) return diameter_max_m;
  double d = 0;
  for (const auto& c : classes) d = std::max(d, c.diameter_m);
  return d;
}

double BallSpec::smallest_diameter_m() const {
  if (!size_table.empty()) return size_table.front().diameter_m;
  if (!use_classes) return diameter_min_m;
  double d = classes.empty() ? 0.0 : classes.front().diameter_m;
  for (const auto& c : classes) d = std::min(d, c.diameter_m);
  return d;
}

double BallSpec::bulk_volume_m3() const { return load_kg / (density_kg_m3 * (1.0 - bed_porosity)); }

SizeTable CoalSpec::sizes() const {
  if (!size_table.empty()) return size_table;
  const RosinRammlerSpec& r = rosin_rammler;
  if (r.given) return rosin_rammler_table(r.d63_m, r.n, r.diameter_min_m, r.diameter_max_m, r.classes);
  return {};
}

double CoalSpec::smallest_diameter_m() const {
  const SizeTable t = sizes();
  return t.empty() ? 2 * radius_m : t.front().diameter_m;
}

double CoalSpec::largest_diameter_m() const {
  const SizeTable t = sizes();
  return t.empty() ? 2 * radius_m : t.back().diameter_m;
}

double CoalSpec::particles_per_kg() const {
  const SizeTable t = sizes();
  if (t.empty()) return 1 / (density_kg_m3 * 4.0 / 3.0 * std::numbers::pi * radius_m * radius_m * radius_m);
  return table_particles_per_kg(t, density_kg_m3);
}

double Scene::speed_fraction_critical() const { return mill.speed_rad_s / mill.critical_speed_rad_s(run.gravity_m_s2); }
double Scene::drum_speed_at(double t) const {
  if (t < 0) return 0.0;
  if (t < run.spinup_s) return mill.speed_rad_s * t / run.spinup_s;
  return mill.speed_rad_s;
}

std::string Scene::where(const std::string& key) const {
  auto it = key_locations.find(key);
  if (it != key_locations.end()) return it->second;
  if (source_path.empty() && name.empty()) return "<scene>";
  return (source_path.empty() ? name : source_path) + " (default value)";
}

const char* pair_type_name(PairType t) {
  switch (t) {
    case PairType::BallBall:
      return "ball_ball";
    case PairType::BallCoal:
      return "ball_coal";
    case PairType::CoalCoal:
      return "coal_coal";
    case PairType::BallWall:
      return "ball_wall";
    case PairType::CoalWall:
      return "coal_wall";
    case PairType::BallEnd:
      return "ball_end";
    case PairType::CoalEnd:
      return "coal_end";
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

const char* engine_kind_name(EngineKind k) { return enum_name(k).data(); }

Scene default_scene() {
  Scene s;
  s.name = "default";
  return s;
}

namespace {

/// Collects the first violation with its location and throws it. Keys are the schema's (scene_schema.h):
/// their names and units are what the messages say.
struct Checker {
  const KeyLocator& where;
  void fail(const std::string& key, const std::string& what) const {
    std::string loc = where ? where(key) : std::string("<scene>");
    throw InputError(loc + ": " + key + ": " + what);
  }
  static std::string num(double v) { return format_key_number(v); }

  /// A value against its key's own range.
  void in_range(const SceneKey& k, double v) const {
    if (k.range.contains(v)) return;
    const char* what = k.range.above_hi && v > k.range.hi ? k.range.above_hi : k.range.bounded() ? "is out of range" : "is not allowed";
    fail(k.dotted(), num(v) + k.unit_suffix() + " " + what + "; allowed: " + k.allowed());
  }
  /// A value against its key's lower bound and an upper bound set by another key ("run.startup_s = 1").
  void at_most(const std::string& key, double v, double hi, const std::string& hi_name, const std::string& hint = "") const {
    if (v <= hi) return;
    const SceneKey& k = scene_key(key);
    fail(key, num(v) + k.unit_suffix() + " is out of range; allowed: " + num(k.range.lo) + " <= value <= " + hi_name + " = " + num(hi) +
                  k.unit_suffix() + hint);
  }
};

/// Every key the scene uses against its range or choices in the schema, in the schema's order.
void check_key_ranges(const Scene& s, const Checker& c) {
  for (const SceneKey& k : scene_keys()) {
    // A key that replaces another (diameter_m) is checked as that key; BallClasses has its own checks.
    if (!k.get || !k.alternative_to.empty() || !k.used_by(s)) continue;
    const KeyValue v = k.get(s);
    if (const auto* d = std::get_if<double>(&v))
      c.in_range(k, *d);
    else if (const auto* i = std::get_if<std::int64_t>(&v))
      c.in_range(k, double(*i));
    else if (const auto* str = std::get_if<std::string>(&v); str && !k.choices.empty()) {
      if (std::find(k.choices.begin(), k.choices.end(), *str) == k.choices.end())
        c.fail(k.dotted(), "'" + *str + "' is not allowed; allowed: " + k.allowed());
    }
  }
}

void check_liner(const Scene& s, const Checker& c) {
  const auto& m = s.mill;
  if (m.liner.kind == LinerKind::Wave) c.at_most("mill.liner.wave_amplitude_m", m.liner.wave_amplitude_m, 0.25 * m.radius_m, "mill.radius_m / 4");
  if (m.liner.kind != LinerKind::Bars || m.liner.lifters <= 0) return;
  c.at_most("mill.liner.lifter_height_m", m.liner.lifter_height_m, 0.25 * m.radius_m, "mill.radius_m / 4");
  const double circumference = 2 * std::numbers::pi * m.radius_m;
  if (m.liner.lifters * m.liner.lifter_width_m > 0.8 * circumference)
    c.fail("mill.liner.lifter_width_m",
           "lifters * width = " + Checker::num(m.liner.lifters * m.liner.lifter_width_m) +
               " m covers more than 80 % of the shell; allowed: width <= " + Checker::num(0.8 * circumference / m.liner.lifters) + " m");
}

/// The key that sets the coal's sizes, for the messages.
std::string coal_size_key(const Scene& s) {
  return !s.coal.size_table.empty() ? "charge.coal.size_table" : s.coal.rosin_rammler.given ? "charge.coal.rosin_rammler" : "charge.coal.radius_m";
}

void check_balls(const Scene& s, const Checker& c) {
  const auto& b = s.balls;
  const auto& m = s.mill;
  if (b.use_classes) {
    if (b.classes.empty()) c.fail("charge.ball_classes", "no classes given; allowed: one or more {diameter_m, mass_fraction}");
    for (size_t i = 0; i < b.classes.size(); ++i) {
      const std::string k = "charge.ball_classes[" + std::to_string(i) + "]";
      if (!(b.classes[i].diameter_m > 0) || !std::isfinite(b.classes[i].diameter_m))
        c.fail(k + ".diameter_m", Checker::num(b.classes[i].diameter_m) + " m is not allowed; allowed: a finite value > 0 m");
      if (!(b.classes[i].mass_fraction > 0) || !std::isfinite(b.classes[i].mass_fraction))
        c.fail(k + ".mass_fraction", Checker::num(b.classes[i].mass_fraction) + " is not allowed; allowed: a finite value > 0");
    }
    double sum = 0;
    for (const auto& bc : b.classes) sum += bc.mass_fraction;
    if (std::abs(sum - 1.0) > 1e-6)
      c.fail("charge.ball_classes", "the mass fractions sum to " + Checker::num(sum) + "; allowed: fractions that sum to 1 (within 1e-6)");
  } else if (!(b.diameter_max_m >= b.diameter_min_m)) {
    c.fail("charge.ball_diameter_max_m", Checker::num(b.diameter_max_m) + " m is below ball_diameter_min_m (" + Checker::num(b.diameter_min_m) +
                                             " m); allowed: a maximum diameter >= the minimum, " + Checker::num(b.diameter_min_m) + " m");
  }
  if (b.largest_diameter_m() > 0.25 * m.radius_m)
    c.fail(!b.size_table.empty() ? "charge.ball_size_table" : b.use_classes ? "charge.ball_classes" : "charge.ball_diameter_max_m",
           "a ball of " + Checker::num(b.largest_diameter_m()) + " m is too large for a mill of radius " + Checker::num(m.radius_m) +
               " m; allowed: diameter <= R/4 = " + Checker::num(0.25 * m.radius_m) + " m");
  if (s.coal.present && s.coal.largest_diameter_m() > 0.5 * m.radius_m)
    c.fail(coal_size_key(s), "coal of radius " + Checker::num(0.5 * s.coal.largest_diameter_m()) + " m is too large for a mill of radius " +
                                 Checker::num(m.radius_m) + " m; allowed: radius <= R/4 = " + Checker::num(0.25 * m.radius_m) + " m");
}

/// A size table (key: its dotted name): two points or more, diameters finite, > 0 and strictly ascending,
/// fractions non-decreasing from 0 at the first point to 1 at the last.
void check_size_table(const SizeTable& t, const std::string& key, const Checker& c) {
  const std::string allowed = "; allowed: [[diameter_m, cumulative mass fraction], ...], two points or more, diameters > 0 and ascending, "
                              "fractions non-decreasing from 0 at the first to 1 at the last";
  if (t.size() < 2) c.fail(key, std::to_string(t.size()) + " point(s)" + allowed);
  for (size_t i = 0; i < t.size(); ++i) {
    const std::string k = key + "[" + std::to_string(i) + "]";
    const double d = t[i].diameter_m, f = t[i].cum_mass_fraction;
    if (!(d > 0) || !std::isfinite(d)) c.fail(k, "diameter " + Checker::num(d) + " m" + allowed);
    if (!(f >= 0 && f <= 1)) c.fail(k, "fraction " + Checker::num(f) + allowed);
    if (i > 0 && !(d > t[i - 1].diameter_m)) c.fail(k, "diameter " + Checker::num(d) + " m is not above the point before's" + allowed);
    if (i > 0 && !(f >= t[i - 1].cum_mass_fraction)) c.fail(k, "fraction " + Checker::num(f) + " is below the point before's" + allowed);
  }
  if (t.front().cum_mass_fraction != 0) c.fail(key + "[0]", "fraction " + Checker::num(t.front().cum_mass_fraction) + allowed);
  if (t.back().cum_mass_fraction != 1) c.fail(key + "[" + std::to_string(t.size() - 1) + "]", "fraction " + Checker::num(t.back().cum_mass_fraction) + allowed);
}

/// The coal's and the balls' size distributions.
void check_size_distributions(const Scene& s, const Checker& c) {
  if (!s.balls.size_table.empty()) check_size_table(s.balls.size_table, "charge.ball_size_table", c);
  if (!s.coal.present) return;
  if (!s.coal.size_table.empty()) check_size_table(s.coal.size_table, "charge.coal.size_table", c);
  const RosinRammlerSpec& r = s.coal.rosin_rammler;
  if (!r.given) return;
  const std::string k = "charge.coal.rosin_rammler";
  if (!(r.d63_m > 0) || !std::isfinite(r.d63_m)) c.fail(k + ".d63_m", Checker::num(r.d63_m) + " m; allowed: a finite value > 0 m");
  if (!(r.n >= 0.3 && r.n <= 10)) c.fail(k + ".n", Checker::num(r.n) + "; allowed: 0.3 <= n <= 10");
  if (!(r.diameter_min_m > 0) || !std::isfinite(r.diameter_min_m))
    c.fail(k + ".diameter_min_m", Checker::num(r.diameter_min_m) + " m; allowed: a finite value > 0 m");
  if (!(r.diameter_max_m > r.diameter_min_m) || !std::isfinite(r.diameter_max_m))
    c.fail(k + ".diameter_max_m", Checker::num(r.diameter_max_m) + " m; allowed: a finite diameter above diameter_min_m = " + Checker::num(r.diameter_min_m) + " m");
  if (!(r.classes >= 1 && r.classes <= 64)) c.fail(k + ".classes", std::to_string(r.classes) + "; allowed: 1 to 64");
}

/// The static bed must stay below the mill axis (the theory and the charge builder assume it).
void check_bed_below_axis(const Scene& s, const Checker& c) {
  const auto& b = s.balls;
  const auto& m = s.mill;
  if (b.bulk_volume_m3() > 0.5 * m.volume_m3())
    c.fail("charge.ball_load_kg", Checker::num(b.load_kg) + " kg of balls fill " + Checker::num(100 * b.bulk_volume_m3() / m.volume_m3()) +
                                      " % of the mill, above its axis; allowed: a load whose bed stays below the axis (<= " +
                                      Checker::num(0.5 * m.volume_m3() * b.density_kg_m3 * (1 - b.bed_porosity)) + " kg)");
  if (s.coal.present) {
    const StaticBed bed = static_bed_at_fill(s, s.coal.fill_fraction);
    if (bed.surface_z_m > 0)
      c.fail("charge.coal.fill_pct", Checker::num(100 * s.coal.fill_fraction) +
                                         " % puts the static bed surface at z = " + Checker::num(bed.surface_z_m) +
                                         " m, above the mill axis; allowed: 0 <= fill_pct <= " + Checker::num(100 * max_fill_below_axis(s)) + " %");
  }
}

void check_run(const Scene& s, const Checker& c) {
  const auto& r = s.run;
  const auto& e = s.engine;
  c.at_most("engine.bullet.shell_segments", e.bullet.shell_segments, std::max(1, s.mill.shell_staves), "mill.shell_staves");
  c.at_most("engine.dem.skin_m", e.dem.skin_m, 0.5 * s.mill.radius_m, "mill.radius_m / 2");
  const double d_max = std::max(s.balls.largest_diameter_m(), s.coal.present ? s.coal.largest_diameter_m() : 0.0);
  if (r.slice_length_m < 1.5 * d_max)
    c.fail("run.slice_length_m", Checker::num(r.slice_length_m) + " m is too thin for the largest particle (" + Checker::num(d_max) +
                                     " m); allowed: >= 1.5 x its diameter = " + Checker::num(1.5 * d_max) + " m");
  if (r.slice_length_m > s.mill.length_m)
    c.fail("run.slice_length_m",
           Checker::num(r.slice_length_m) + " m is longer than the mill (" + Checker::num(s.mill.length_m) + " m); allowed: <= mill.length_m");
  c.at_most("run.startup_s", r.startup_s, r.duration_s, "run.duration_s");
  c.at_most("run.spinup_s", r.spinup_s, r.startup_s, "run.startup_s", " (statistics start after the spin-up; set run.spinup_s too, e.g. both 0)");
}

/// Outputs that are written into others: the particle fields live in the frames.
void check_outputs(const Scene& s, const Checker& c) {
  if (s.outputs.particle_forces && !(s.outputs.frames_every_s > 0))
    c.fail("outputs.particle_forces", "true with outputs.frames_every_s = 0: the fields are written into the particle frames; allowed: "
                                      "false, or true with outputs.frames_every_s > 0");
}

/// The shell model and its sensors (outputs.vibration): what one key alone cannot say.
void check_vibration(const Scene& s, const Checker& c) {
  const VibrationSpec& v = s.outputs.vibration;
  if (!v.enabled) return;
  c.at_most("mill.shell.thickness_m", shell_thickness_m(s), 0.1 * s.mill.radius_m, "mill.radius_m / 10", " (a thin shell)");
  if (!(v.band_low_hz < v.band_high_hz))
    c.fail("outputs.vibration.band_low_hz", Checker::num(v.band_low_hz) + " Hz is not below band_high_hz = " + Checker::num(v.band_high_hz) +
                                                " Hz; allowed: band_low_hz < band_high_hz");
  c.at_most("outputs.vibration.band_high_hz", v.band_high_hz, v.ceiling_hz, "outputs.vibration.ceiling_hz", " (no mode above the ceiling)");
  const double bins = 360.0 / v.bin_deg;
  if (std::abs(bins - std::round(bins)) > 1e-9)
    c.fail("outputs.vibration.bin_deg", Checker::num(v.bin_deg) + " deg does not divide 360; allowed: 360 / bin_deg a whole number");
  if (v.psd_segment & (v.psd_segment - 1))
    c.fail("outputs.vibration.psd_segment", std::to_string(v.psd_segment) + " samples; allowed: a power of two (16 ... 1048576)");
}

/// The DEM's stiffness keys: each is read by one stiffness rule only, so one given for another rule would be
/// ignored without a word.
void check_dem_stiffness(const Scene& s, const Checker& c) {
  const DemSettings& d = s.engine.dem;
  const bool hertz = d.contact_law == DemContactLaw::HertzMindlin;
  const auto given = [&](const char* key) { return s.key_locations.count(key) > 0; };
  if (hertz && d.stiffness != DemStiffness::Modulus)
    c.fail("engine.dem.stiffness", "'" + std::string(enum_name(d.stiffness)) + "' with engine.dem.contact_law = \"hertz_mindlin\", which takes its stiffness from " +
                                       "[materials]; allowed: \"modulus\" (or contact_law = \"linear\")");
  if (given("engine.dem.contact_time_s") && (hertz || d.stiffness != DemStiffness::ContactTime))
    c.fail("engine.dem.contact_time_s", "is read only with engine.dem.stiffness = \"contact_time\" (this scene: \"" + std::string(enum_name(d.stiffness)) + "\", law " +
                                            std::string(enum_name(d.contact_law)) + "); allowed: set engine.dem.stiffness = \"contact_time\" too, or leave it out");
  if (given("engine.dem.stiffness_N_m") && (hertz || d.stiffness != DemStiffness::Constant))
    c.fail("engine.dem.stiffness_N_m", "is read only with engine.dem.stiffness = \"constant\" (this scene: \"" + std::string(enum_name(d.stiffness)) + "\", law " +
                                           std::string(enum_name(d.contact_law)) + "); allowed: set engine.dem.stiffness = \"constant\" too, or leave it out");
  if (!hertz && d.stiffness == DemStiffness::Constant && !(d.stiffness_N_m > 0))
    c.fail("engine.dem.stiffness_N_m", Checker::num(d.stiffness_N_m) + " N/m with engine.dem.stiffness = \"constant\"; allowed: > 0 N/m");
}

/// The work the scene implies, before anything is built.
void check_size(const Scene& s, const Checker& c) {
  const auto& r = s.run;
  const SceneSize size = estimate_scene_size(s);
  if (!(size.particles() <= r.max_particles)) {
    const bool coal_most = size.coal > size.balls;
    c.fail(coal_most                        ? coal_size_key(s)
           : !s.balls.size_table.empty()    ? "charge.ball_size_table"
           : s.balls.use_classes            ? "charge.ball_classes"
                                            : "charge.ball_diameter_min_m",
           "the scene implies about " + Checker::num(size.particles()) + " particles (" + Checker::num(size.balls) + " balls, " +
               Checker::num(size.coal) + " coal) and about " + Checker::num(size.memory_bytes(s.engine.kind) / 1e9) + " GB of memory with the " +
               engine_kind_name(s.engine.kind) + " engine; allowed: at most run.max_particles = " + Checker::num(r.max_particles) +
               " particles (raise run.max_particles if you mean it)");
  }
  if (!(size.lattice_sites <= kLatticeSitesPerParticle * r.max_particles))
    c.fail("mill.radius_m",
           "the charge builder's initial packing would scan about " + Checker::num(size.lattice_sites) + " lattice sites in a mill of radius " +
               Checker::num(s.mill.radius_m) + " m; allowed: at most " + Checker::num(kLatticeSitesPerParticle) +
               " x run.max_particles = " + Checker::num(kLatticeSitesPerParticle * r.max_particles) + " (a smaller mill or larger particles)");
}

}  // namespace

void validate_scene(const Scene& s, const KeyLocator& where) {
  const Checker c{where};
  // Each key's own range first ([run] leads the schema: gravity turns a fraction of critical speed into
  // rad/s, so a bad g must not be blamed on the mill speed), then the checks that relate keys.
  check_key_ranges(s, c);
  check_liner(s, c);
  check_size_distributions(s, c);
  check_balls(s, c);
  check_bed_below_axis(s, c);
  check_run(s, c);
  check_vibration(s, c);
  check_outputs(s, c);
  check_dem_stiffness(s, c);
  check_size(s, c);
}

}  // namespace millsim
