#include "run/bench_liggghts.h"

#include <sys/resource.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <regex>

#include "charge/charge.h"
#include "engine/engine.h"
#include "liggghts/liggghts_case.h"
#include "liggghts/liggghts_replay.h"
#include "util/process_launcher.h"
#include "util/error.h"

namespace millsim {

bool liggghts_available() { return !find_on_path("liggghts").empty() && !find_on_path("mpirun").empty(); }

nlohmann::json run_liggghts_case(const std::string& case_name, const Scene& scene, int ranks) {
  namespace fs = std::filesystem;
  char tmpl[] = "/tmp/millsim-bench-liggghts-XXXXXX";
  if (!mkdtemp(tmpl)) throw RunError("bench: cannot create a temporary folder for the LIGGGHTS case");
  const std::string dir = tmpl;
  struct Cleanup {
    std::string d;
    ~Cleanup() {
      std::error_code ec;
      fs::remove_all(d, ec);
    }
  } cleanup{dir};

  const Charge charge = build_charge(scene);
  // One dump at most (a whole number of steps, about the run's length): the peer is timed, not read back.
  const double dt = check_engine(scene, charge).dt_s;
  LiggghtsCaseOptions o;
  o.ranks = ranks;
  const double total_s = scene.run.duration_s - scene.start_time_s();
  o.dump_every_s = std::max(1.0, std::floor(total_s / dt)) * dt;
  const LiggghtsCaseInfo info = write_liggghts_case(scene, charge, dir + "/case", o);

  // /usr/bin/time is not a Debian base package: the peak memory of the ranks comes from getrusage of the
  // children (the largest child's maximum resident set).
  ProcessSpec run;
  run.argv = {"sh", dir + "/case/run.sh"};
  run.env = {"NP=" + std::to_string(ranks)};
  run.log_path = dir + "/stdout.txt";
  const ProcessResult st = launch_process(run);
  if (st.exit_status != 0) {
    throw RunError("bench: LIGGGHTS on " + std::to_string(ranks) + " ranks failed (exit " + std::to_string(st.exit_status) +
                   "): " + log_tail(dir + "/stdout.txt", 2000, false));
  }
  rusage ru{};
  getrusage(RUSAGE_CHILDREN, &ru);

  const LiggghtsLog lg = read_liggghts_log(dir + "/case/log.liggghts");
  const double loop_s = lg.loop_s;
  const long steps = lg.steps, atoms = lg.atoms;
  if (steps == 0 || !(loop_s > 0)) throw RunError("bench: no 'Loop time' line in " + dir + "/case/log.liggghts");
  if (lg.ranks != ranks) throw RunError("bench: LIGGGHTS ran on " + std::to_string(lg.ranks) + " ranks, not the " + std::to_string(ranks) + " asked for (" + dir + "/case/log.liggghts)");

  nlohmann::json j;
  j["case"] = case_name;
  j["engine"] = "liggghts";
  j["precision"] = "float64";
  j["threads"] = ranks;
  j["particles"] = atoms;
  j["balls"] = charge.report.balls;
  j["coal"] = charge.report.coal;
  j["dt_s"] = info.dt_s;
  j["steps"] = steps;
  j["wall_s"] = loop_s;
  j["cpu_s"] = loop_s * ranks;
  j["wall_s_per_sim_s"] = loop_s / (double(steps) * info.dt_s);
  j["particle_steps_per_s"] = double(steps) * double(atoms) / loop_s;
  j["peak_rss_MB"] = ru.ru_maxrss / 1024.0;
  j["state_hash"] = "-";
  j["escaped"] = 0;
  return j;
}

}  // namespace millsim
