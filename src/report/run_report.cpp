#include "report/run_report.h"

#include <csignal>

#include "run/run_summary.h"
#include "util/error.h"
#include "util/format.h"

namespace millsim {
namespace {

/// The summary lines: scene, engine, counts and dt; simulated and wall time; power; escaped and overlap.
void print_summary(const std::string& scene_name, const Measurements& j, const std::string& out_dir, std::ostream& out) {
  const auto num = [&](const char* name) { return format_significant(j.number(name), 3); };
  // Bond's formula holds below critical speed; above it the summary holds null (theory/empirical_power.h).
  const std::string bond = j.number("fraction_of_critical_speed") >= 1 ? "none, its formula holds below critical speed" : num("bond_power_kW") + " kW";
  out << run_header_line(scene_name, j.text("engine"), j.count("balls"), j.count("coal"), j.number("dt_s")) << "\n"
      << "  simulated " << num("simulated_s") << " s in " << num("wall_s") << " s wall (" << num("wall_s_per_simulated_s")
      << " wall s per simulated s, " << num("particle_steps_per_s") << " particle-steps/s)\n"
      << "  power " << num("power_W_per_m") << " W/m, " << num("power_kW_full_mill") << " kW for the full mill (Bond: " << bond << "); torque balance error " << num("torque_balance_rel_error") << "\n"
      << "  escaped " << j.count("escaped") << ", max overlap " << num("max_overlap_rel") << " of the radius; wrote " << out_dir << "\n";
}

}  // namespace

int report_run(const std::string& scene_name, const RunOutcome& outcome, const std::string& out_dir, std::ostream& out, std::ostream& err) {
  const Measurements& j = outcome.summary;
  print_summary(scene_name, j, out_dir, out);
  if (!j.text("overlap_warning").empty()) err << "millsim run: warning: " << j.text("overlap_warning") << std::endl;
  if (outcome.failed) {
    err << "millsim run: stopped by a health check: " << outcome.failure << "\n  (outputs written and marked partial)" << std::endl;
    return kExitRun;
  }
  if (outcome.interrupted) {
    err << "millsim run: interrupted (" << interrupt_signal_name() << "); outputs written and marked partial"
        << std::endl;
    if (!outcome.checkpoint.empty()) err << "  continue with: millsim run --resume " << out_dir << std::endl;
    return interrupted_exit_status();
  }
  if (outcome.stopped)
    out << "  stopped at t = " << format_significant(j.number("stopped_at_s"), 4) << " s as asked; continue with: millsim run --resume " << out_dir
        << "\n";
  return 0;
}

}  // namespace millsim
