// millsim bench: the benchmark table (report/bench_report.h). Each row runs in its own process (so peak
// memory is per row): build the charge, settle, spin up, then time a fixed stretch of rotation at full speed.
#include <iostream>

#include "app/cli_util.h"
#include "app/commands.h"
#include "report/bench_report.h"

namespace millsim::app {

int cmd_bench(int argc, char** argv) {
  cxxopts::Options opts(argv[0],
                        "Benchmark table: wall seconds per simulated second and particle-steps per second for fixed\n"
                        "scenes, each in its own process. Writes DIR/bench.csv and DIR/bench.md.");
  add_engine_option(opts, "engines to run, comma-separated: bullet, dem", "bullet");
  opts.add_options()("cases",
                     "cases to run, comma-separated (paper-balls, paper-coal15, study-coal15, paper-balls-long, paper-balls-360, scale-1k, scale-4k, scale-16k, "
                     "scale-64k), all (the three paper cases) or scaling (the four scale cases)",
                     cxxopts::value<std::string>()->default_value("paper-balls,paper-coal15"))(
      "dem-threads", "DEM variants, comma-separated: auto (all threads, adaptive policy: the default), or N (N threads, fixed)",
      cxxopts::value<std::string>()->default_value("auto"))(
      "bullet-threads", "Bullet variants, comma-separated: 1 (Bullet's own solver order: the default), or N (N solver domains on N threads, fixed)",
      cxxopts::value<std::string>()->default_value("1"))("liggghts",
                                                            "also run every case through LIGGGHTS on 1 and 2 MPI ranks (needs liggghts, mpirun)")(
      "busy", "run every row with a competing process keeping one core busy")(
      "vibration", "also run every DEM variant with the shell's vibration model on ([outputs.vibration] defaults), for its cost")(
      "particle-fields", "also run every DEM and Bullet variant with the particle fields on (outputs.particle_forces), for their cost")(
      "stl-liner", "also run every DEM and Bullet variant with the case's liner read as a triangle mesh (its STL, written to DIR/liners), for its cost")(
      "mixed", "start every row from its charge in a random index order (as a long run's charge becomes), not the builder's lattice order")("settle", "settling time before timing, s",
                                                                              cxxopts::value<double>()->default_value("0.5"))(
      "measure", "simulated rotation time that is timed, s", cxxopts::value<double>()->default_value("0.2"))(
      "child", "internal: run one case and print JSON", cxxopts::value<std::string>());
  add_set_option(opts, "extra scene override for every case (repeatable)");
  add_out_option(opts, "output directory", "out/bench");
  add_quiet_option(opts);
  cxxopts::ParseResult r;
  if (!parse_command(opts, argc, argv, r)) return 0;
  BenchRequest q;
  q.timing = {r["settle"].as<double>(), r["measure"].as<double>(), r.count("mixed") > 0};
  q.extra = set_args(r);
  q.resolve = resolve_scene_path;
  if (const std::string child = text_arg(r, "child"); !child.empty()) {
    std::cout << run_bench_child(child, q.timing, q.extra, q.resolve).dump() << std::endl;
    return 0;
  }
  check_bench_timing(q.timing);
  for (EngineKind e : parse_engine_list(r["engine"].as<std::string>())) q.engines.push_back(engine_kind_name(e));
  q.cases = bench_case_names(r["cases"].as<std::string>());
  for (const auto& v : parse_list(r["dem-threads"].as<std::string>())) {
    q.dem_variants.push_back({v});
    for (const auto& x : bench_dem_variant(v)) q.dem_variants.back().push_back(x);
  }
  if (r.count("vibration")) {
    const auto plain = q.dem_variants;
    for (auto v : plain) {
      v[0] += ", shell vibration";
      v.push_back("outputs.vibration.enabled=true");
      q.dem_variants.push_back(v);
    }
  }
  q.bullet_variants.clear();
  for (const auto& v : parse_list(r["bullet-threads"].as<std::string>())) q.bullet_variants.push_back(bench_bullet_variant(v));
  if (r.count("particle-fields")) {
    // The fields are measured every step; a bench row writes no frames (no output directory), so this is the
    // engines' cost alone.
    for (auto* variants : {&q.dem_variants, &q.bullet_variants}) {
      const auto plain = *variants;
      for (auto v : plain) {
        v[0] += v[0].empty() ? "particle fields" : ", particle fields";
        v.insert(v.end(), {"outputs.particle_forces=true", "outputs.frames_every_s=0.05"});
        variants->push_back(v);
      }
    }
  }
  q.liggghts = r.count("liggghts") > 0;
  q.busy = r.count("busy") > 0;
  q.stl_liner = r.count("stl-liner") > 0;
  q.dir = out_arg(r, "millsim bench");
  q.quiet = quiet(r);
  return run_bench(q);
}

}  // namespace millsim::app
