// millsim bench: the benchmark table. Each case runs in its own process (so peak memory is per case):
// build the charge, settle, spin up, then time a fixed stretch of rotation at full speed.
#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <ctime>
#include <fstream>
#include <random>
#include <iostream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>

#include "app/bench_liggghts.h"
#include "app/cli_util.h"
#include "app/commands.h"
#include "engine/dem/dem_engine.h"
#include "engine/frame_totals.h"
#include "run/runner.h"
#include "scene/scene_loader.h"
#include "util/error.h"
#include "util/format.h"
#include "util/output.h"

namespace millsim::app {
namespace {

struct BenchCase {
  const char* name;
  const char* scene;
  std::vector<std::string> sets;
  const char* what;
};

const std::vector<BenchCase>& bench_cases() {
  static const std::vector<BenchCase> cases = {
      {"paper-balls", "paper/fill0.toml", {}, "paper mill, 0.25 m ball-only slice"},
      {"paper-coal15", "paper/fill15.toml", {}, "paper mill, 0.25 m slice at 15 % fill (coal r = 0.01 m)"},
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

/// The scene of a bench row: the case's scene and overrides, the bench's run settings (settle, spin up
/// over 0.2 s, 0.1 s at full speed, then the timed stretch), `extra`, and the observers that write outputs
/// off (the engine is timed with the health monitor, the power meter and the runner's charge-motion
/// statistics). The parent validates every row's scene with it before the first child runs.
Scene case_scene(const BenchCase& c, const std::string& engine, double settle_s, double measure_s, const std::vector<std::string>& extra) {
  std::vector<std::string> sets = c.sets;
  for (const auto& x : {"engine.kind=" + engine, "run.settle_s=" + std::to_string(settle_s), std::string("run.spinup_s=0.2"),
                        std::string("run.startup_s=0.2"), "run.duration_s=" + std::to_string(0.3 + measure_s), std::string("run.on_health=\"warn\"")})
    sets.push_back(x);
  for (const auto& e : extra) sets.push_back(e);
  for (const char* off : {"outputs.tracker=false", "outputs.profile=false", "outputs.shell_impacts=false", "outputs.shell_sensor=false",
                          "outputs.collision_spectrum=false"})
    sets.push_back(off);
  return load_scene(resolve_scene_path(c.scene), sets);
}

/// The charge with its balls, and its coal, each in a random order (seeded): the index order a long run's
/// charge reaches as it mixes. The builder's order is a lattice's, in space order, which flatters an engine
/// whose memory follows the index.
Charge mixed_order(const Charge& c, std::uint64_t seed) {
  Charge m = c;
  std::mt19937_64 rng(seed);
  auto first_coal = std::find_if(m.particles.begin(), m.particles.end(), [](const Particle& p) { return p.species != Species::Ball; });
  std::shuffle(m.particles.begin(), first_coal, rng);
  std::shuffle(first_coal, m.particles.end(), rng);
  return m;
}

/// Runs one case in this process (through the runner, no files) and prints its result as one JSON line.
int run_child(const BenchCase& c, const std::string& engine, double settle_s, double measure_s, const std::vector<std::string>& extra, bool mixed) {
  const Scene scene = case_scene(c, engine, settle_s, measure_s, extra);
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
  if (timer.dem) {
    const DemPhaseTimes& p = timer.phases;
    // Shares of the stretch's wall time; "observers": what the steps leave (the runner's observers).
    const double w = timer.wall_s;
    j["phase_share"] = {{"drift", p.drift_s / w},     {"rebuild", p.rebuild_s / w}, {"owner", p.owner_s / w},
                        {"partner", p.partner_s / w}, {"gather", p.gather_s / w},   {"serial", p.serial_s / w},
                        {"observers", (w - p.total_s()) / w}};
  }
  std::cout << j.dump() << std::endl;
  return 0;
}

std::string machine_line() {
  std::string cpu = "unknown CPU";
  std::ifstream f("/proc/cpuinfo");
  for (std::string line; std::getline(f, line);)
    if (line.rfind("model name", 0) == 0) {
      cpu = line.substr(line.find(':') + 2);
      break;
    }
  return cpu + ", " + std::to_string(std::thread::hardware_concurrency()) + " hardware threads";
}

/// One row to run: a case on an engine, with its variant's scene settings.
struct BenchRow {
  std::string case_name, engine;  // engine: bullet, dem or liggghts
  std::string variant;            // dem: "auto" or a thread count; liggghts: ranks; bullet: ""
  std::vector<std::string> sets;  // the variant's scene overrides
};

/// A process that keeps one core busy until it is killed (the "busy machine" rows).
class Competitor {
 public:
  Competitor() {
    pid_ = fork();
    if (pid_ == 0) {
      volatile unsigned long spin = 0;
      for (;;) spin = spin + 1;
    }
    if (pid_ < 0) throw RunError("bench --busy: cannot start the competing process (fork failed)");
  }
  ~Competitor() {
    kill(pid_, SIGKILL);
    waitpid(pid_, nullptr, 0);
  }

 private:
  pid_t pid_ = -1;
};

/// The parts of a DEM step, as the child's phase_share names them (DemPhaseTimes, and what the steps leave).
constexpr const char* kPhases[] = {"drift", "rebuild", "owner", "partner", "gather", "serial", "observers"};

/// A row's contacts per particle, ns per contact-step (wall time over steps x contacts, each pair counted at
/// both particles) and, for a DEM row, its phase shares, joined by sep; empty cells where the row has none
/// (LIGGGHTS rows).
std::string contact_cost_cells(const nlohmann::json& j, const std::string& sep) {
  std::vector<std::string> cells;
  const double cpp = j.value("contacts_per_particle", 0.0);
  cells.push_back(cpp > 0 ? format_number("%.3f", cpp) : "");
  const double contact_steps = double(j["steps"].get<long>()) * cpp * double(j["particles"].get<size_t>());
  cells.push_back(contact_steps > 0 ? format_number("%.1f", 1e9 * j["wall_s"].get<double>() / contact_steps) : "");
  for (const char* phase : kPhases)
    cells.push_back(j.contains("phase_share") ? format_number("%.3f", j["phase_share"][phase].get<double>()) : "");
  std::string out;
  for (size_t i = 0; i < cells.size(); ++i) out += (i ? sep : "") + cells[i];
  return out;
}

/// bench.md: the table, and per case the speed against the LIGGGHTS rows (wall s per simulated s, same load).
std::string markdown_table(const std::vector<nlohmann::json>& rows) {
  std::ostringstream md;
  md << "Machine: " << machine_line() << "; millsim " MILLSIM_VERSION " (" MILLSIM_BUILD_TYPE ")\n\n"
     << "| case | engine | load | particles | dt s | wall s per simulated s | particle-steps/s | peak memory MB | x LIGGGHTS 1 rank | x LIGGGHTS 2 "
        "ranks |\n"
     << "|---|---|---|---|---|---|---|---|---|---|\n";
  auto peer = [&](const nlohmann::json& j, int ranks) -> std::string {
    for (const auto& p : rows)
      if (p["engine"] == "liggghts" && p["case"] == j["case"] && p["load"] == j["load"] && p["threads"].get<int>() == ranks)
        return format_number("%.2f", p["wall_s_per_sim_s"].get<double>() / j["wall_s_per_sim_s"].get<double>());
    return "";
  };
  for (const auto& j : rows) {
    std::string engine = j["engine"].get<std::string>() + " (" + j["precision"].get<std::string>() + ", " + std::to_string(j["threads"].get<int>()) +
                         (j["engine"] == "liggghts" ? " ranks" : " thr");
    if (j["thread_policy"] != "-") engine += ", " + j["thread_policy"].get<std::string>();
    engine += ")";
    md << "| " << j["case"].get<std::string>() << " | " << engine << " | " << j["load"].get<std::string>() << " | " << j["particles"].get<size_t>()
       << " | " << format_number("%.3g", j["dt_s"].get<double>()) << " | " << format_number("%.2f", j["wall_s_per_sim_s"].get<double>()) << " | "
       << format_number("%.3g", j["particle_steps_per_s"].get<double>()) << " | " << format_number("%.0f", j["peak_rss_MB"].get<double>()) << " | "
       << (j["engine"] == "liggghts" ? "" : peer(j, 1)) << " | " << (j["engine"] == "liggghts" ? "" : peer(j, 2)) << " |\n";
  }
  md << "\nx LIGGGHTS: the LIGGGHTS row's wall s per simulated s over this row's (> 1: faster than the peer), same case and load. "
        "LIGGGHTS is timed over its whole run (settling included, from its Loop time line), the engines over the last "
        "stretch at full speed.\n";
  // Where the time goes: per contact, and for the DEM part by part.
  md << "\n| case | engine | load | contacts per particle | ns per contact-step | drift | rebuild | owner | partner | gather | serial | observers |\n"
     << "|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const auto& j : rows) {
    if (j["engine"] == "liggghts") continue;
    md << "| " << j["case"].get<std::string>() << " | " << j["engine"].get<std::string>() << " (" << j["threads"].get<int>() << " thr) | "
       << j["load"].get<std::string>() << " | " << contact_cost_cells(j, " | ") << " |\n";
  }
  md << "\nContacts per particle: the mean over every 16th step of the timed stretch, a pair counted at both of its particles and a "
        "wall contact once; ns per contact-step: the stretch's wall time over steps x particles x that mean. The DEM's parts "
        "(shares of the stretch's wall time, thread 0's clock, a pass ending at its closing barrier): drift = half kick, drift "
        "and list check; rebuild = list builds; owner = pair and wall forces, and each thread's list of wall contacts; partner = "
        "each particle's sums and the second half kick; gather = drum torque, deepest overlap and the frame's totals per "
        "block, the frame's copy in the charge's order and the threads' wall contacts into it (neither on the bench's "
        "steps: its observers read only the totals); "
        "serial = adding up the blocks; "
        "observers = the rest of the stretch (health monitor, power meter, charge motion).\n";
  return md.str();
}

}  // namespace

int cmd_bench(int argc, char** argv) {
  cxxopts::Options opts(argv[0],
                        "Benchmark table: wall seconds per simulated second and particle-steps per second for fixed\n"
                        "scenes, each in its own process. Writes DIR/bench.csv and DIR/bench.md.");
  add_engine_option(opts, "engines to run, comma-separated: bullet, dem", "bullet");
  opts.add_options()("cases",
                     "cases to run, comma-separated (paper-balls, paper-coal15, paper-balls-long, paper-balls-360, scale-1k, scale-4k, scale-16k, "
                     "scale-64k), all (the three paper cases) or scaling (the four scale cases)",
                     cxxopts::value<std::string>()->default_value("paper-balls,paper-coal15"))(
      "dem-threads", "DEM variants, comma-separated: auto (all threads, adaptive policy: the default), or N (N threads, fixed)",
      cxxopts::value<std::string>()->default_value("auto"))("liggghts",
                                                            "also run every case through LIGGGHTS on 1 and 2 MPI ranks (needs liggghts, mpirun)")(
      "busy", "run every row with a competing process keeping one core busy")(
      "mixed", "start every row from its charge in a random index order (as a long run's charge becomes), not the builder's lattice order")("settle", "settling time before timing, s",
                                                                              cxxopts::value<double>()->default_value("0.5"))(
      "measure", "simulated rotation time that is timed, s", cxxopts::value<double>()->default_value("0.2"))(
      "child", "internal: run one case and print JSON", cxxopts::value<std::string>()->default_value(""));
  add_set_option(opts, "extra scene override for every case (repeatable)");
  add_out_option(opts, "output directory", "out/bench");
  add_quiet_option(opts);
  opts.add_options()("h,help", "print this help");
  auto r = parse_or_throw(opts, argc, argv);
  if (handle_help(opts, r)) return 0;
  const double settle = r["settle"].as<double>(), measure = r["measure"].as<double>();
  if (!(settle >= 0.2)) throw InputError("--settle: must be >= 0.2 s");
  if (!(measure > 0)) throw InputError("--measure: must be > 0 s");
  const std::vector<std::string> extra = set_args(r);
  const std::string child = r["child"].as<std::string>();
  if (!child.empty()) {
    // case:engine, or case:liggghts:ranks
    const auto colon = child.find(':');
    const std::string name = child.substr(0, colon), rest = colon == std::string::npos ? "" : child.substr(colon + 1);
    for (const auto& c : bench_cases()) {
      if (name != c.name) continue;
      if (rest.rfind("liggghts:", 0) == 0) {
        std::cout << run_liggghts_case(c.name, case_scene(c, "dem", settle, measure, extra), std::stoi(rest.substr(9))).dump() << std::endl;
        return 0;
      }
      return run_child(c, rest, settle, measure, extra, r.count("mixed") > 0);
    }
    throw InputError("--child: unknown case " + child);
  }

  std::vector<std::string> engines, cases;
  for (EngineKind e : parse_engine_list(r["engine"].as<std::string>())) engines.push_back(engine_kind_name(e));
  std::string case_list = r["cases"].as<std::string>();
  if (case_list == "all") case_list = "paper-balls,paper-coal15,paper-balls-long";
  if (case_list == "scaling") case_list = "scale-1k,scale-4k,scale-16k,scale-64k";
  for (const auto& c : parse_list(case_list)) {
    bool known = false;
    for (const auto& bc : bench_cases()) known = known || c == bc.name;
    if (!known)
      throw InputError("--cases: '" + c +
                       "' is not a case; allowed: paper-balls, paper-coal15, paper-balls-long, paper-balls-360, scale-1k, scale-4k, scale-16k, "
                       "scale-64k, all, scaling");
    cases.push_back(c);
  }
  std::vector<std::vector<std::string>> dem_variants;  // per item: variant name, then its sets
  for (const auto& v : parse_list(r["dem-threads"].as<std::string>())) {
    if (v == "auto") {
      dem_variants.push_back({"auto"});
      continue;
    }
    char* end = nullptr;
    const long n = std::strtol(v.c_str(), &end, 10);
    if (v.empty() || *end != '\0' || n < 1 || n > 256)
      throw InputError("--dem-threads: '" + v + "' is not allowed; allowed: auto, or a thread count from 1 to 256");
    dem_variants.push_back({v, "engine.dem.threads=" + v, "engine.dem.thread_policy=\"fixed\""});
  }
  const bool with_liggghts = r.count("liggghts") > 0, busy = r.count("busy") > 0, mixed = r.count("mixed") > 0;
  if (with_liggghts && !liggghts_available()) throw InputError("--liggghts: liggghts or mpirun is not on the PATH (Debian: liggghts, openmpi-bin)");

  std::vector<BenchRow> plan;
  for (const auto& c : cases) {
    for (const auto& e : engines) {
      if (e != "dem") {
        plan.push_back({c, e, "", {}});
        continue;
      }
      for (const auto& v : dem_variants) plan.push_back({c, e, v[0], std::vector<std::string>(v.begin() + 1, v.end())});
    }
    if (with_liggghts)
      for (int ranks : {1, 2}) plan.push_back({c, "liggghts", std::to_string(ranks), {}});
  }
  // Every row's scene is loaded and validated before the first child runs.
  for (const auto& row : plan)
    for (const auto& bc : bench_cases())
      if (bc.name == row.case_name) {
        std::vector<std::string> sets = row.sets;
        sets.insert(sets.end(), extra.begin(), extra.end());
        case_scene(bc, row.engine == "bullet" ? "bullet" : "dem", settle, measure, sets);
      }
  const std::string dir = out_arg(r, "millsim bench");
  make_output_dir(dir);

  // The children are this same program (popen runs a shell, so /proc/self/exe must be read here).
  char exe[4096] = {0};
  if (readlink("/proc/self/exe", exe, sizeof exe - 1) <= 0) throw RunError("cannot find the millsim executable (/proc/self/exe)");
  std::vector<nlohmann::json> rows;
  // The tables are rewritten (atomically) after every row, so a long bench that is stopped keeps the rows it finished.
  auto write_tables = [&]() {
    AtomicFile csv(join_path(dir, "bench.csv"));
    // The machine and millsim's version are in bench.md's first line (no comment lines in a CSV).
    csv << "case,engine,precision,threads,thread_policy,load,particles,balls,coal,dt_s,steps,wall_s,cpu_s,wall_s_per_sim_s,particle_steps_per_s,"
           "peak_rss_MB,state_hash,contacts_per_particle,ns_per_contact_step";
    for (const char* phase : kPhases) csv << ",share_" << phase;
    csv << "\n";
    for (const auto& j : rows) {
      char line[512];
      std::snprintf(line, sizeof line, "%s,%s,%s,%d,%s,%s,%zu,%d,%d,%.6g,%ld,%.3f,%.3f,%.3f,%.4g,%.1f,%s", j["case"].get<std::string>().c_str(),
                    j["engine"].get<std::string>().c_str(), j["precision"].get<std::string>().c_str(), j["threads"].get<int>(),
                    j["thread_policy"].get<std::string>().c_str(), j["load"].get<std::string>().c_str(), j["particles"].get<size_t>(),
                    j["balls"].get<int>(), j["coal"].get<int>(), j["dt_s"].get<double>(), j["steps"].get<long>(), j["wall_s"].get<double>(),
                    j["cpu_s"].get<double>(), j["wall_s_per_sim_s"].get<double>(), j["particle_steps_per_s"].get<double>(),
                    j["peak_rss_MB"].get<double>(), j["state_hash"].get<std::string>().c_str());
      csv << line << "," << contact_cost_cells(j, ",") << "\n";
    }
    csv.commit();
    const std::string md = markdown_table(rows);
    write_file_atomic(join_path(dir, "bench.md"), md);
    return md;
  };

  for (const auto& row : plan) {
    std::string cmd = "'" + std::string(exe) + "' bench --child " + row.case_name + ":" + row.engine +
                      (row.engine == "liggghts" ? ":" + row.variant : "") + " --settle " + std::to_string(settle) + " --measure " +
                      std::to_string(measure) + (mixed ? " --mixed" : "");
    for (const auto& x : row.sets) cmd += " --set '" + x + "'";
    for (const auto& x : extra) cmd += " --set '" + x + "'";
    const std::string label =
        row.case_name + " (" + row.engine + (row.variant.empty() ? "" : " " + row.variant) + (busy ? ", 1 core busy" : "") + ")";
    if (!quiet(r)) std::cerr << "bench: " << label << " ..." << std::flush;
    std::string out;
    int st = 0;
    {
      std::unique_ptr<Competitor> load;
      if (busy) load = std::make_unique<Competitor>();
      FILE* p = popen(cmd.c_str(), "r");
      char buf[4096];
      while (size_t n = fread(buf, 1, sizeof buf, p)) out.append(buf, n);
      st = pclose(p);
    }
    if (st != 0 || out.find('{') == std::string::npos) throw RunError("bench " + label + " failed: " + out);
    // The child's result is its last line, one JSON object.
    while (!out.empty() && out.back() == '\n') out.pop_back();
    const size_t last_line = out.rfind('\n');
    nlohmann::json j = nlohmann::json::parse(out.substr(last_line == std::string::npos ? 0 : last_line + 1));
    j["load"] = std::string(busy ? "1 core busy" : "idle") + (mixed ? " (mixed order)" : "");  // no comma: a CSV field
    if (!j.contains("thread_policy")) j["thread_policy"] = "-";
    rows.push_back(j);
    if (!quiet(r)) std::cerr << " " << rows.back()["wall_s_per_sim_s"].get<double>() << " wall s per simulated s" << std::endl;
    write_tables();
  }

  std::cout << write_tables();
  return 0;
}

}  // namespace millsim::app
