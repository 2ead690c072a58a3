#include "run/bench.h"

#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <ctime>
#include <iostream>
#include <memory>
#include <random>
#include <sstream>

#include "engine/dem/dem_engine.h"
#include "engine/engine.h"
#include "engine/frame_totals.h"
#include "run/bench_liggghts.h"
#include "run/runner.h"
#include "scene/scene_loader.h"
#include "util/error.h"

namespace millsim {

const std::vector<BenchCase>& bench_cases() {
  static const std::vector<BenchCase> cases = {
      {"paper-balls", "paper/fill0.toml", {}, "paper mill, 0.25 m ball-only slice"},
      {"paper-coal15", "paper/fill15.toml", {}, "paper mill, 0.25 m slice at 15 % fill (coal r = 0.01 m)"},
      // The settled study's coal (r = 0.02 m, 8x fewer coal spheres than the paper's) at the same fill.
      {"study-coal15", "paper/fill15.toml", {"charge.coal.radius_m=0.02"}, "paper mill, 0.25 m slice at 15 % fill (coal r = 0.02 m)"},
      {"paper-balls-long", "paper/fill0.toml", {"run.slice_length_m=1.0"}, "paper mill, 1.0 m ball-only slice (4x longer)"},
      // Cost against the wall count: the paper ball slice with a 360-stave shell instead of 72 (same lifters).
      {"paper-balls-360", "paper/fill0.toml", {"mill.shell_staves=360"}, "paper mill, 0.25 m ball-only slice, 360 shell staves"},
      // Cost against particle count: the paper's ball charge (11 900 balls per metre) in slices of 1 000 to 64 000 balls.
      {"scale-1k", "paper/fill0.toml", {"run.slice_length_m=0.09"}, "paper mill, ~1 070 balls (the thinnest slice allowed: 1.5 x 0.06 m)"},
      {"scale-4k", "paper/fill0.toml", {"run.slice_length_m=0.336"}, "paper mill, ~4 000 balls"},
      {"scale-16k", "paper/fill0.toml", {"run.slice_length_m=1.344"}, "paper mill, ~16 000 balls"},
      {"scale-64k", "paper/fill0.toml", {"run.slice_length_m=5.376"}, "paper mill, ~64 000 balls"},
  };
  return cases;
}

std::vector<std::string> bench_case_names(const std::string& list) {
  std::string expanded = list;
  if (list == "all") expanded = "paper-balls,paper-coal15,paper-balls-long";
  if (list == "scaling") expanded = "scale-1k,scale-4k,scale-16k,scale-64k";
  std::vector<std::string> names;
  std::stringstream ss(expanded);
  for (std::string c; std::getline(ss, c, ',');) {
    if (c.empty()) continue;
    if (std::none_of(bench_cases().begin(), bench_cases().end(), [&](const BenchCase& bc) { return c == bc.name; }))
      throw InputError("--cases: '" + c +
                       "' is not a case; allowed: paper-balls, paper-coal15, study-coal15, paper-balls-long, paper-balls-360, scale-1k, scale-4k, scale-16k, "
                       "scale-64k, all, scaling");
    names.push_back(c);
  }
  return names;
}

namespace {

/// v as a whole number from 1 to `most`, or 0 when it is not one.
long thread_count(const std::string& v, long most) {
  char* end = nullptr;
  const long n = std::strtol(v.c_str(), &end, 10);
  return v.empty() || *end != '\0' || n < 1 || n > most ? 0 : n;
}

}  // namespace

std::vector<std::string> bench_dem_variant(const std::string& v) {
  if (v == "auto") return {};
  if (thread_count(v, 256) == 0) throw InputError("--dem-threads: '" + v + "' is not allowed; allowed: auto, or a thread count from 1 to 256");
  return {"engine.dem.threads=" + v, "engine.dem.thread_policy=\"fixed\""};
}

std::vector<std::string> bench_bullet_variant(const std::string& v) {
  const long n = thread_count(v, 64);
  if (n == 0) throw InputError("--bullet-threads: '" + v + "' is not allowed; allowed: a thread count from 1 to 64 (1: Bullet's own solver order)");
  if (n == 1) return {""};
  return {v + " domains", "engine.bullet.solver_domains=" + v, "engine.bullet.threads=" + v, "engine.bullet.thread_policy=\"fixed\""};
}

void check_bench_timing(const BenchTiming& t) {
  if (!(t.settle_s >= 0.2)) throw InputError("--settle: must be >= 0.2 s");
  if (!(t.measure_s > 0)) throw InputError("--measure: must be > 0 s");
}

namespace {

double thread_cpu_s() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

/// Times the end of a run, from t_start_s to run.duration_s: wall clock, this thread's CPU time and the
/// steps. As an extra observer it sees each step after the runner's own (health, power, charge motion), so
/// the timed stretch holds their work on every step as well as the engine's.
class StretchTimer final : public Observer {
 public:
  explicit StretchTimer(double t_start_s) : t_start_(t_start_s) {}
  /// A DEM engine whose phase times the stretch also takes (set before the run starts; nullptr: none).
  const DemEngine* dem = nullptr;
  FrameParts reads(const Frame&) const override { return FrameParts::totals; }  // the frame's totals only
  void begin(const RunContext& ctx, const Frame&) override {
    g_ = ctx.scene.run.gravity_m_s2;
    half_dt_ = 0.5 * ctx.engine.dt_s;
    t_end_ = ctx.scene.run.duration_s;
  }
  void observe(const Frame& f) override {
    // The runner stops at the first step with t >= duration - dt/2; the stretch starts likewise.
    if (!started_ && f.time_s >= t_start_ - half_dt_) {
      started_ = true;
      step0_ = f.step;
      wall0_ = std::chrono::steady_clock::now();
      cpu0_ = thread_cpu_s();
      if (dem) phases0_ = dem->phase_times();
    }
    if (!started_ || done_) return;
    // Contacts per particle, from every 16th frame of the stretch (each pair counts at both particles).
    if ((f.step - step0_) % 16 == 0) {
      contact_sum_ += double(frame_totals(f, g_).contact_sum);
      particle_samples_ += double(f.size());
    }
    if (f.time_s >= t_end_ - half_dt_) {
      done_ = true;
      cpu_s = thread_cpu_s() - cpu0_;
      wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0_).count();
      steps = f.step - step0_;
      if (dem) {
        const DemPhaseTimes& p = dem->phase_times();
        phases = DemPhaseTimes{p.drift_s - phases0_.drift_s,     p.rebuild_s - phases0_.rebuild_s, p.owner_s - phases0_.owner_s,
                               p.partner_s - phases0_.partner_s, p.gather_s - phases0_.gather_s,   p.serial_s - phases0_.serial_s,
                               p.steps - phases0_.steps};
      }
    }
  }
  /// Mean contacts per particle over the stretch (each pair at both of its particles, a wall contact once). 1
  double contacts_per_particle() const { return particle_samples_ > 0 ? contact_sum_ / particle_samples_ : 0.0; }
  void finish(Measurements&, bool) override {}

  double wall_s = 0;  ///< s
  double cpu_s = 0;   ///< s
  long steps = 0;
  DemPhaseTimes phases;  ///< the DEM engine's parts over the stretch (dem set only)

 private:
  double t_start_, t_end_ = 0, half_dt_ = 0, g_ = 0;
  bool started_ = false, done_ = false;
  DemPhaseTimes phases0_;
  double contact_sum_ = 0, particle_samples_ = 0;
  long step0_ = 0;
  std::chrono::steady_clock::time_point wall0_;
  double cpu0_ = 0;
};

}  // namespace

Scene bench_case_scene(const BenchCase& c, const std::string& scene_path, const std::string& engine, const BenchTiming& t,
                       const std::vector<std::string>& extra) {
  std::vector<std::string> sets = c.sets;
  for (const auto& x : {"engine.kind=" + engine, "run.settle_s=" + std::to_string(t.settle_s), std::string("run.spinup_s=0.2"),
                        std::string("run.startup_s=0.2"), "run.duration_s=" + std::to_string(0.3 + t.measure_s), std::string("run.on_health=\"warn\"")})
    sets.push_back(x);
  // The run's other observers off, unless an extra override turns one on again (--set outputs.shell_impacts=true
  // has the engine list its wall contacts every step, as a study run does).
  for (const char* off : {"outputs.tracker=false", "outputs.profile=false", "outputs.shell_impacts=false", "outputs.shell_sensor=false",
                          "outputs.collision_spectrum=false"})
    sets.push_back(off);
  for (const auto& e : extra) sets.push_back(e);
  return load_scene(scene_path, sets);
}

Charge mixed_order(const Charge& c, std::uint64_t seed) {
  Charge m = c;
  std::mt19937_64 rng(seed);
  auto first_coal = std::find_if(m.particles.begin(), m.particles.end(), [](const Particle& p) { return p.species != Species::Ball; });
  std::shuffle(m.particles.begin(), first_coal, rng);
  std::shuffle(first_coal, m.particles.end(), rng);
  return m;
}

nlohmann::json run_bench_row(const BenchCase& c, const Scene& scene, bool mixed) {
  StretchTimer timer(0.3);  // settled, spun up, 0.1 s at full speed
  RunOptions ro;
  ro.extra_observers = {&timer};
  // The engine make_engine builds; the timer reads a DEM engine's phases.
  ro.engine_factory = [&timer, mixed](const Scene& s, const Charge& built) {
    std::unique_ptr<Engine> engine = make_engine(s, mixed ? mixed_order(built, s.run.seed) : built);
    timer.dem = dynamic_cast<const DemEngine*>(engine.get());
    return engine;
  };
  const RunOutcome out = run_scene(scene, ro);
  if (out.failed) throw RunError("bench case " + std::string(c.name) + ": " + out.failure);
  const Measurements& s = out.summary;
  const double dt = s.number("dt_s");
  const double sim = timer.steps * dt;
  rusage ru{};
  getrusage(RUSAGE_SELF, &ru);
  nlohmann::json j;
  j["case"] = c.name;
  j["engine"] = s.text("engine");
  j["precision"] = s.text("precision");
  j["threads"] = s.count("threads");
  j["thread_policy"] = scene.engine.kind == EngineKind::Dem ? std::string(enum_name(scene.engine.dem.thread_policy)) : std::string("-");
  if (scene.engine.kind == EngineKind::Bullet && scene.engine.bullet.solver_domains > 1)
    // No comma: the value is a cell of bench.csv, which quotes nothing.
    j["thread_policy"] = std::to_string(scene.engine.bullet.solver_domains) + " domains " + std::string(enum_name(scene.engine.bullet.thread_policy));
  j["particles"] = s.count("particles");
  j["balls"] = s.count("balls");
  j["coal"] = s.count("coal");
  j["dt_s"] = dt;
  j["steps"] = timer.steps;
  j["wall_s"] = timer.wall_s;
  j["cpu_s"] = timer.cpu_s;
  j["wall_s_per_sim_s"] = timer.wall_s / sim;
  j["particle_steps_per_s"] = double(timer.steps) * s.number("particles") / timer.wall_s;
  j["peak_rss_MB"] = ru.ru_maxrss / 1024.0;
  j["state_hash"] = out.state_hash;
  j["escaped"] = s.count("escaped");
  j["contacts_per_particle"] = timer.contacts_per_particle();
  // The shell's vibration model (--vibration rows): an observer on top of the bench's health and power meters.
  j["vibration"] = scene.outputs.vibration.enabled;
  j["vibration_modes"] = scene.outputs.vibration.enabled ? s.count("vibration_modes") : 0;
  j["particle_fields"] = scene.outputs.particle_forces;
  j["stl_liner"] = scene.mill.liner.kind == LinerKind::Stl;
  if (timer.dem) {
    const DemPhaseTimes& p = timer.phases;
    // Shares of the stretch's wall time; "observers": what the steps leave (the runner's observers).
    const double w = timer.wall_s;
    j["phase_share"] = {{"drift", p.drift_s / w},     {"rebuild", p.rebuild_s / w}, {"owner", p.owner_s / w},
                        {"partner", p.partner_s / w}, {"gather", p.gather_s / w},   {"serial", p.serial_s / w},
                        {"observers", (w - p.total_s()) / w}};
  }
  return j;
}

nlohmann::json run_bench_child(const std::string& child, const BenchTiming& t, const std::vector<std::string>& extra, const ScenePathResolver& resolve) {
  check_bench_timing(t);
  // case:engine, or case:liggghts:ranks
  const auto colon = child.find(':');
  const std::string name = child.substr(0, colon), rest = colon == std::string::npos ? "" : child.substr(colon + 1);
  for (const auto& c : bench_cases()) {
    if (name != c.name) continue;
    if (rest.rfind("liggghts:", 0) == 0) return run_liggghts_case(c.name, bench_case_scene(c, resolve(c.scene), "dem", t, extra), std::stoi(rest.substr(9)));
    return run_bench_row(c, bench_case_scene(c, resolve(c.scene), rest, t, extra), t.mixed);
  }
  throw InputError("--child: unknown case " + child);
}

std::vector<std::string> bench_child_argv(const std::string& exe, const BenchRow& row, const BenchTiming& t, const std::vector<std::string>& extra) {
  std::vector<std::string> argv = {exe, "bench", "--child", row.case_name + ":" + row.engine + (row.engine == "liggghts" ? ":" + row.variant : ""),
                                   "--settle", std::to_string(t.settle_s), "--measure", std::to_string(t.measure_s)};
  if (t.mixed) argv.push_back("--mixed");
  for (const auto& x : row.sets) argv.insert(argv.end(), {"--set", x});
  for (const auto& x : extra) argv.insert(argv.end(), {"--set", x});
  return argv;
}

Competitor::Competitor() {
  pid_ = fork();
  if (pid_ == 0) {
    volatile unsigned long spin = 0;
    for (;;) spin = spin + 1;
  }
  if (pid_ < 0) throw RunError("bench --busy: cannot start the competing process (fork failed)");
}

Competitor::~Competitor() {
  kill(pid_, SIGKILL);
  waitpid(pid_, nullptr, 0);
}

nlohmann::json launch_bench_row(const ProcessFn& process, const std::string& exe, const BenchRow& row, const BenchTiming& t,
                                const std::vector<std::string>& extra, bool busy) {
  const std::string label = row.case_name + " (" + row.engine + (row.variant.empty() ? "" : " " + row.variant) + (busy ? ", 1 core busy" : "") + ")";
  ProcessSpec spec;
  spec.argv = bench_child_argv(exe, row, t, extra);
  spec.capture = true;
  ProcessResult r;
  {
    std::unique_ptr<Competitor> load;
    if (busy) load = std::make_unique<Competitor>();
    r = process(spec);
  }
  std::string out = r.output;
  if (r.exit_status != 0 || out.find('{') == std::string::npos) throw RunError("bench " + label + " failed: " + out);
  // The child's result is its last line, one JSON object.
  while (!out.empty() && out.back() == '\n') out.pop_back();
  const size_t last_line = out.rfind('\n');
  nlohmann::json j = nlohmann::json::parse(out.substr(last_line == std::string::npos ? 0 : last_line + 1));
  j["load"] = std::string(busy ? "1 core busy" : "idle") + (t.mixed ? " (mixed order)" : "");  // no comma: a CSV field
  if (!j.contains("thread_policy")) j["thread_policy"] = "-";
  return j;
}

}  // namespace millsim
