// millsim stability [--engine bullet,dem] [--cases ...] --out DIR
#include "app/cli_util.h"
#include "app/commands.h"
#include "run/stability.h"
#include "run/stability_sweep.h"
#include "util/error.h"

namespace millsim::app {

int cmd_stability(int argc, char** argv) {
  cxxopts::Options opts(argv[0],
                        "Stiff and extreme cases on the lab mill, for each engine: each must end in a physically sensible\n"
                        "result or a clear refusal. Writes DIR/stability.csv (case,engine,expected,observed,pass).");
  add_engine_option(opts, "engines, comma-separated: bullet, dem", "bullet,dem");
  opts.add_options()("cases", "cases, comma-separated, or all", cxxopts::value<std::string>()->default_value("all"))(
      "quick", "the short versions the test suite runs");
  add_out_option(opts, "output directory", "out/stability");
  cxxopts::ParseResult r;
  if (!parse_command(opts, argc, argv, r)) return 0;
  const std::vector<EngineKind> engines = parse_engine_list(r["engine"].as<std::string>());
  std::vector<std::string> names = stability_case_names();
  if (r["cases"].as<std::string>() != "all") {
    names = parse_list(r["cases"].as<std::string>());
    check_stability_cases(names, "--cases");
  }
  const std::string dir = out_arg(r, "millsim stability");
  const std::string lab = resolve_scene_path("lab/lab_mill.toml");
  return run_stability_sweep(names, engines, lab, r.count("quick") > 0, dir) ? kExitRun : 0;
}

}  // namespace millsim::app
