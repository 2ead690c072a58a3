#include "run/stability.h"

#include <chrono>
#include <cmath>
#include <sstream>

#include "charge/charge.h"
#include "engine/engine.h"
#include "observe/charge_state.h"
#include "run/convergence.h"
#include "run/runner.h"
#include "scene/scene_loader.h"
#include "util/error.h"

namespace millsim {
namespace {

/// Records what a long run must conserve: particle count and mass, and the kinetic energy over time.
class ConservationProbe final : public Observer {
 public:
  void begin(const RunContext& ctx, const Frame& f) override {
    g_ = ctx.scene.run.gravity_m_s2;
    startup_ = ctx.scene.run.startup_s;
    count0_ = f.size();
    mass0_ = charge_sums(f, g_).mass_kg;
  }
  void observe(const Frame& f) override {
    count1_ = f.size();
    if (f.time_s < startup_) return;
    const ChargeSums s = charge_sums(f, g_);
    mass1_ = s.mass_kg;
    kinetic_.push_back(s.kinetic_J);
    max_kinetic_ = std::max(max_kinetic_, s.kinetic_J);
  }
  void finish(Measurements&, bool) override {}
  /// Mean kinetic energy of the last third of the statistics window over that of the middle third.
  double energy_creep() const {
    const size_t n = kinetic_.size();
    if (n < 9) return 1.0;
    double mid = 0, last = 0;
    for (size_t i = n / 3; i < 2 * n / 3; ++i) mid += kinetic_[i];
    for (size_t i = 2 * n / 3; i < n; ++i) last += kinetic_[i];
    return (last / double(n - 2 * n / 3)) / (mid / double(2 * n / 3 - n / 3));
  }
  double g_ = 9.81, startup_ = 0, mass0_ = 0, mass1_ = 0, max_kinetic_ = 0;
  size_t count0_ = 0, count1_ = 0;
  std::vector<double> kinetic_;
};

enum class Expect { Refusal, Run };

struct CaseDef {
  const char* name;
  Expect expect;
  const char* expected;  // what a correct outcome is
  std::vector<std::string> sets;
  const char* refusal_key = "";  // a refusal must name this key
};

const std::vector<CaseDef>& cases() {
  static const std::vector<CaseDef> list = {
      {"stiff_contacts",
       Expect::Refusal,
       "stiffness x1000 at the unchanged time step: refused, naming engine.dt_s and the largest allowed value",
       {},
       "engine.dt_s"},
      {"dt_above_limit",
       Expect::Refusal,
       "a time step above the stable limit: refused (dem) or stopped by a named health check (bullet)",
       {},
       "engine.dt_s"},
      {"speed_zero", Expect::Refusal, "0 r/min: refused, naming mill.speed_rpm", {"mill.speed_rpm=0"}, "mill.speed_rpm"},
      {"speed_30pct", Expect::Run, "30 % of critical on a bare shell: runs; cascading", {"mill.speed_frac_critical=0.3", "mill.liner.lifters=0"}},
      {"speed_100pct", Expect::Run, "100 % of critical: runs; no health failure", {"mill.speed_frac_critical=1.0"}},
      {"speed_150pct", Expect::Run, "150 % of critical: runs; detected as centrifuging", {"mill.speed_frac_critical=1.5"}},
      {"empty_mill", Expect::Refusal, "an empty mill: refused, naming charge.ball_load_kg", {"charge.ball_load_kg=0.001"}, "charge.ball_load_kg"},
      {"single_ball", Expect::Run, "a single ball: runs; stays inside, no health failure", {"charge.ball_load_kg=0.35"}},
      {"filled_to_axis",
       Expect::Run,
       "coal up to the axis: runs; no health failure",
       {"charge.coal.fill_pct=36", "charge.coal.radius_m=0.012", "run.slice_length_m=0.2"}},
      {"filled_beyond_axis",
       Expect::Refusal,
       "coal above the axis: refused, naming charge.coal.fill_pct",
       {"charge.coal.fill_pct=45", "charge.coal.radius_m=0.006"},
       "charge.coal.fill_pct"},
      {"restitution_0",
       Expect::Run,
       "restitution 0: runs; energy bounded",
       {"contact.ball_ball.restitution=0", "contact.ball_wall.restitution=0", "contact.ball_end.restitution=0"}},
      {"restitution_1",
       Expect::Run,
       "restitution 1: runs; energy bounded, no blow-up",
       {"contact.ball_ball.restitution=1", "contact.ball_wall.restitution=1", "contact.ball_end.restitution=1"}},
      {"friction_0_smooth",
       Expect::Run,
       "friction 0 on a smooth shell: no lifting (centre of mass within 5 deg of the bottom)",
       {"mill.liner.lifters=0", "contact.ball_ball.friction=0", "contact.ball_wall.friction=0", "contact.ball_end.friction=0"}},
      {"size_ratio_1_10",
       Expect::Run,
       "particles of 1:10 size ratio (coal r = 1.25 mm with 25 mm balls): runs, or is stopped by a named health check; never silent garbage",
       {"charge.coal.fill_pct=1", "charge.coal.radius_m=0.00125"}},
      {"long_run", Expect::Run, "a long run: no drift of mass or particle count, no creeping energy gain (last third / middle third < 1.15)", {}},
  };
  return list;
}

std::string shorten(const std::string& s, size_t n = 160) { return s.size() <= n ? s : s.substr(0, n) + "..."; }

}  // namespace

std::vector<std::string> stability_case_names() {
  std::vector<std::string> v;
  for (const auto& c : cases()) v.push_back(c.name);
  return v;
}

StabilityResult run_stability_case(const std::string& name, EngineKind engine, const std::string& lab, bool quick) {
  const CaseDef* def = nullptr;
  for (const auto& c : cases())
    if (name == c.name) def = &c;
  if (!def) throw InputError("stability case '" + name + "' does not exist");
  StabilityResult r;
  r.name = name;
  r.engine = engine_kind_name(engine);
  r.expected = def->expected;
  const bool long_run = name == "long_run";
  const double duration = long_run ? (quick ? 6.0 : 20.0) : (quick ? 1.2 : 3.0);
  std::vector<std::string> sets = {
      "engine.kind=" + std::string(r.engine),       "run.settle_s=0.4",       "run.spinup_s=0.2",      "run.startup_s=0.5",
      "run.duration_s=" + std::to_string(duration), "run.on_health=\"stop\"", "outputs.tracker=false", "outputs.profile=true"};
  if (name == "size_ratio_1_10") sets.push_back(std::string("run.duration_s=") + (quick ? "0.7" : "1.5"));
  sets.insert(sets.end(), def->sets.begin(), def->sets.end());
  const auto t0 = std::chrono::steady_clock::now();
  std::ostringstream obs;
  try {
    // The time-step cases need the engine's own limit: take it from the scene as it stands, then break it.
    if (name == "stiff_contacts" || name == "dt_above_limit") {
      Scene probe = load_scene(lab, sets);
      const Charge charge = build_charge(probe);
      const double dt0 = make_engine(probe, charge)->info().dt_s;
      if (name == "stiff_contacts") {
        if (engine == EngineKind::Bullet) {
          r.observed = "not applicable: Bullet's contacts are rigid constraints with no stiffness to raise";
          r.pass = true;
          return r;
        }
        for (const std::string& k : stiffness_scale_sets(probe, 1000.0)) sets.push_back(k);
        sets.push_back("engine.dt_s=" + std::to_string(dt0));
      } else {
        sets.push_back("engine.dt_s=" + std::to_string(engine == EngineKind::Bullet ? 10 * dt0 : 2 * dt0));
      }
    }
    const Scene scene = load_scene(lab, sets);
    ConservationProbe probe;
    RunOptions o;
    o.extra_observers.push_back(&probe);
    const RunOutcome out = run_scene(scene, o);
    const Measurements& j = out.summary;
    std::ostringstream health;
    for (const auto& [check, n] : j.counts("health")) health << (health.tellp() ? "," : "{") << "\"" << check << "\":" << n;
    health << "}";
    obs << "ran " << j.number("rotation_s") << " s: regime " << j.text("regime", "?") << ", com angle "
        << (j.has("com_angle_deg") ? j.number("com_angle_deg") : 0.0) << " deg, power " << j.number("power_W_per_m") << " W/m, max overlap "
        << j.number("max_overlap_rel") << ", escaped " << j.count("escaped") << ", health " << health.str();
    if (out.failed) obs << "; stopped: " << shorten(out.failure);
    const bool healthy = !out.failed && j.count("escaped") == 0;
    if (def->expect == Expect::Refusal) {
      // Bullet has no stable-step limit to refuse by; a far too long step must be stopped by a named check.
      r.pass = name == "dt_above_limit" && engine == EngineKind::Bullet && out.failed && out.failure.find("check '") != std::string::npos;
    } else if (name == "speed_30pct") {
      r.pass = healthy && j.text("regime") == "cascading";
    } else if (name == "speed_150pct") {
      r.pass = healthy && j.text("regime") == "centrifuging";
    } else if (name == "friction_0_smooth") {
      const double a = j.has("com_angle_deg") ? j.number("com_angle_deg") : 180.0;
      r.pass = healthy && (a < 5.0 || a > 355.0);
    } else if (name == "size_ratio_1_10") {
      r.pass = healthy || (out.failed && out.failure.find("check '") != std::string::npos && j.count("escaped") == 0);
    } else if (name == "long_run") {
      const double creep = probe.energy_creep();
      obs << "; particles " << probe.count0_ << " -> " << probe.count1_ << ", mass " << probe.mass0_ << " -> " << probe.mass1_
          << " kg, kinetic energy last/middle third " << creep;
      r.pass = healthy && probe.count0_ == probe.count1_ && std::abs(probe.mass1_ - probe.mass0_) <= 1e-9 * probe.mass0_ && creep < 1.15;
    } else {
      r.pass = healthy;
    }
  } catch (const InputError& e) {
    obs << "refused: " << shorten(e.what());
    r.pass = def->expect == Expect::Refusal && std::string(e.what()).find(def->refusal_key) != std::string::npos;
  }
  r.observed = obs.str();
  r.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return r;
}

}  // namespace millsim
