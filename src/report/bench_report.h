// BenchReport: `millsim bench`'s parent side: the rows (run/bench.h) each run in a child process, and
// after every row the tables DIR/bench.csv and DIR/bench.md rewritten (atomically), so a long bench that is
// stopped keeps the rows it finished.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "run/bench.h"
#include "util/process_launcher.h"

namespace millsim {

/// What a bench is run with.
struct BenchRequest {
  std::vector<std::string> engines;                   ///< bullet, dem
  std::vector<std::string> cases;                     ///< case names (bench_case_names)
  std::vector<std::vector<std::string>> dem_variants;  ///< per DEM variant: its name, then its overrides
  std::vector<std::vector<std::string>> bullet_variants = {{""}};  ///< per Bullet variant: its name ("" the default), then its overrides
  bool liggghts = false;                              ///< also every case through LIGGGHTS on 1 and 2 ranks
  bool busy = false;                                  ///< every row with a competing process on one core
  bool stl_liner = false;                             ///< every engine row again with the case's liner as a mesh (its STL)
  BenchTiming timing;                                 ///< settle, measure, mixed order
  std::vector<std::string> extra;                     ///< --set overrides for every case
  std::string dir;                                    ///< output directory
  bool quiet = false;                                 ///< no progress lines
  ScenePathResolver resolve;                          ///< finds a case's scene file
};

/// DIR/liners/CASE.stl, absolute: the STL of a case's liner that its --stl-liner rows read.
std::string bench_liner_path(const std::string& dir, const std::string& case_name);

/// The rows of a bench: every case on every engine (each DEM variant), its --stl-liner twins, then its LIGGGHTS rows.
std::vector<BenchRow> plan_bench(const BenchRequest& q);

/// bench.csv's text.
std::string bench_csv(const std::vector<nlohmann::json>& rows);

/// bench.md: the table, and per case the speed against the LIGGGHTS rows (wall s per simulated s, same load).
std::string bench_markdown(const std::vector<nlohmann::json>& rows);

/// Runs every row (`process` starts the children: launch_process, or a stand-in in tests), rewriting the
/// tables after each, and prints bench.md. Returns 0.
int run_bench(const BenchRequest& q, const ProcessFn& process = launch_process);

}  // namespace millsim
