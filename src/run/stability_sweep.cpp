#include "run/stability_sweep.h"

#include <cstdio>
#include <iostream>

#include "engine/engine.h"
#include "run/interrupt.h"
#include "run/stability.h"
#include "util/error.h"
#include "util/output.h"

namespace millsim {
namespace {

/// `t` as a CSV field: in double quotes, its own double quotes made single.
std::string quoted(std::string t) {
  for (auto& c : t)
    if (c == '"') c = '\'';
  return "\"" + t + "\"";
}

}  // namespace

void check_stability_cases(const std::vector<std::string>& names, const std::string& option) {
  for (const auto& n : names) {
    bool known = false;
    for (const auto& k : stability_case_names()) known = known || k == n;
    if (!known) throw InputError(option + ": '" + n + "' is not a stability case; allowed: all or any of the names in millsim stability --help");
  }
}

int run_stability_sweep(const std::vector<std::string>& cases, const std::vector<EngineKind>& engines, const std::string& lab, bool quick,
                        const std::string& dir) {
  make_output_dir(dir);
  AtomicFile csv(join_path(dir, "stability.csv"));
  csv << "case,engine,expected,observed,pass,wall_s\n";
  int failed = 0;
  for (const auto& n : cases)
    for (EngineKind e : engines) {
      const StabilityResult s = run_stability_case(n, e, lab, quick);
      // Stopped by a signal (SIGINT, SIGTERM, SIGHUP): the case that was running says nothing; no table.
      if (interrupt_requested()) throw RunError("stability case " + n + " (" + engine_kind_name(e) + "); stability.csv not written");
      csv << s.name << "," << s.engine << "," << quoted(s.expected) << "," << quoted(s.observed) << "," << (s.pass ? 1 : 0) << "," << s.wall_s << "\n";
      std::printf("%-20s %-7s %-4s %s\n", s.name.c_str(), s.engine.c_str(), s.pass ? "pass" : "FAIL", s.observed.c_str());
      std::fflush(stdout);
      failed += !s.pass;
    }
  csv.commit();
  std::cout << "wrote " << join_path(dir, "stability.csv") << "; " << failed << " case(s) failed\n";
  return failed;
}

}  // namespace millsim
