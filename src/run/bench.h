// Bench: the rows of `millsim bench`. Each row is a fixed case (a scene and overrides) on one engine and
// variant, run in its own process (so peak memory is per row): build the charge, settle, spin up, then time
// a fixed stretch of rotation at full speed. The child prints its row as one JSON line; the parent
// (report/bench_report.h) collects the rows into the tables.
#pragma once

#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "charge/charge.h"
#include "util/process_launcher.h"
#include "scene/scene.h"

namespace millsim {

/// A case of the table.
struct BenchCase {
  const char* name;               ///< e.g. "paper-balls"
  const char* scene;              ///< scene file under scenes/
  std::vector<std::string> sets;  ///< its overrides
  const char* what;               ///< one line
};

/// The cases of the table.
const std::vector<BenchCase>& bench_cases();

/// The case names of --cases: a comma-separated list, "all" (the three paper cases) or "scaling" (the four
/// scale cases); InputError for a name that is not a case.
std::vector<std::string> bench_case_names(const std::string& list);

/// A DEM variant of --dem-threads: "auto" (no overrides) or a thread count N (N threads, fixed policy);
/// InputError otherwise. Returns the overrides.
std::vector<std::string> bench_dem_variant(const std::string& v);

/// A Bullet variant of --bullet-threads: "1" (the default: one domain, Bullet's own order, no overrides) or
/// N >= 2 (N solver domains on N threads, fixed policy); InputError otherwise. Returns the variant's name
/// ("" or "N domains") and then its overrides.
std::vector<std::string> bench_bullet_variant(const std::string& v);

/// The timing of a bench row: settling before it, and the simulated rotation timed. s
struct BenchTiming {
  double settle_s = 0.5;   ///< >= 0.2 (InputError otherwise). s
  double measure_s = 0.2;  ///< > 0. s
  bool mixed = false;      ///< start from the charge in a random index order
};

/// Refuses a timing out of range (InputError naming --settle or --measure).
void check_bench_timing(const BenchTiming& t);

/// The scene of a bench row: the case's scene (`scene_path`, resolved by the caller) and overrides, the
/// bench's run settings (settle, spin up over 0.2 s, 0.1 s at full speed, then the timed stretch), the
/// observers that write outputs off, then `extra` (which may turn one on again).
Scene bench_case_scene(const BenchCase& c, const std::string& scene_path, const std::string& engine, const BenchTiming& t,
                       const std::vector<std::string>& extra);

/// The charge with its balls, and its coal, each in a random order (seeded): the index order a long run's
/// charge reaches as it mixes. The builder's order is a lattice's, in space order, which flatters an engine
/// whose memory follows the index.
Charge mixed_order(const Charge& c, std::uint64_t seed);

/// Runs one row in this process (through the runner, no files) and returns it (case, engine, threads,
/// particles, dt, steps, wall and CPU time, speed, peak memory, state hash, contacts, DEM phase shares).
nlohmann::json run_bench_row(const BenchCase& c, const Scene& scene, bool mixed);

/// Finds a case's scene file (the command's resolve_scene_path: as given, then under scenes/).
using ScenePathResolver = std::function<std::string(const std::string&)>;

/// The child's side of a row: `child` is "case:engine" or "case:liggghts:ranks"; returns the row (the
/// LIGGGHTS peer's through bench_liggghts.h). InputError for an unknown case.
nlohmann::json run_bench_child(const std::string& child, const BenchTiming& t, const std::vector<std::string>& extra, const ScenePathResolver& resolve);

/// One row to run: a case on an engine, with its variant's scene settings.
struct BenchRow {
  std::string case_name, engine;  ///< engine: bullet, dem or liggghts
  std::string variant;            ///< dem: "auto" or a thread count; liggghts: ranks; bullet: "" (the default) or "N domains"
  std::vector<std::string> sets;  ///< the variant's scene overrides
};

/// The argv of the child process that runs `row` (this program's `bench --child`).
std::vector<std::string> bench_child_argv(const std::string& exe, const BenchRow& row, const BenchTiming& t, const std::vector<std::string>& extra);

/// A process that keeps one core busy until it is destroyed (the "busy machine" rows).
class Competitor {
 public:
  Competitor();
  ~Competitor();
  Competitor(const Competitor&) = delete;
  Competitor& operator=(const Competitor&) = delete;

 private:
  int pid_ = -1;
};

/// Runs `row` in a child process started by `process` (with a Competitor when busy) and returns its JSON
/// line with "load" set. Throws RunError when the child fails.
nlohmann::json launch_bench_row(const ProcessFn& process, const std::string& exe, const BenchRow& row, const BenchTiming& t,
                                const std::vector<std::string>& extra, bool busy);

}  // namespace millsim
