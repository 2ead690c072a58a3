// millsim stability [--engine bullet,dem] [--cases ...] --out DIR
#include <cstdio>
#include <iostream>

#include "app/cli_util.h"
#include "app/commands.h"
#include "run/stability.h"
#include "util/error.h"
#include "util/output.h"

namespace millsim::app {

int cmd_stability(int argc, char** argv) {
  cxxopts::Options opts(argv[0],
                        "Stiff and extreme cases on the lab mill, for each engine: each must end in a physically sensible\n"
                        "result or a clear refusal. Writes DIR/stability.csv (case,engine,expected,observed,pass).");
  add_engine_option(opts, "engines, comma-separated: bullet, dem", "bullet,dem");
  opts.add_options()("cases", "cases, comma-separated, or all", cxxopts::value<std::string>()->default_value("all"))(
      "quick", "the short versions the test suite runs");
  add_out_option(opts, "output directory", "out/stability");
  opts.add_options()("h,help", "print this help");
  auto r = parse_or_throw(opts, argc, argv);
  if (handle_help(opts, r)) return 0;
  const std::vector<EngineKind> engines = parse_engine_list(r["engine"].as<std::string>());
  std::vector<std::string> names = stability_case_names();
  if (r["cases"].as<std::string>() != "all") {
    names = parse_list(r["cases"].as<std::string>());
    for (const auto& n : names) {
      bool known = false;
      for (const auto& k : stability_case_names()) known = known || k == n;
      if (!known) throw InputError("--cases: '" + n + "' is not a stability case; allowed: all or any of the names in millsim stability --help");
    }
  }
  const std::string dir = out_arg(r, "millsim stability");
  const std::string lab = resolve_scene_path("lab/lab_mill.toml");
  make_output_dir(dir);
  AtomicFile csv(join_path(dir, "stability.csv"));
  csv << "case,engine,expected,observed,pass,wall_s\n";
  int failed = 0;
  for (const auto& n : names)
    for (EngineKind e : engines) {
      const StabilityResult s = run_stability_case(n, e, lab, r.count("quick") > 0);
      auto q = [](std::string t) {
        for (auto& c : t)
          if (c == '"') c = '\'';
        return "\"" + t + "\"";
      };
      csv << s.name << "," << s.engine << "," << q(s.expected) << "," << q(s.observed) << "," << (s.pass ? 1 : 0) << "," << s.wall_s << "\n";
      std::printf("%-20s %-7s %-4s %s\n", s.name.c_str(), s.engine.c_str(), s.pass ? "pass" : "FAIL", s.observed.c_str());
      std::fflush(stdout);
      failed += !s.pass;
    }
  csv.commit();
  std::cout << "wrote " << join_path(dir, "stability.csv") << "; " << failed << " case(s) failed\n";
  return failed ? kExitRun : 0;
}

}  // namespace millsim::app
