// report_run (report/run_report.h) on hand-made outcomes: the summary lines on stdout at three significant
// digits, the overlap warning, the health-check failure and the interruption on stderr, the "stopped at"
// line with how to continue, and the exit status of each (0, kExitRun = 3, 128 + SIGINT = 130).
#include <doctest/doctest.h>

#include <sstream>
#include <string>

#include "report/run_report.h"
#include "run/interrupt.h"

using namespace millsim;

namespace {

/// A finished run's summary with numbers whose three-digit forms are worked out by hand below.
RunOutcome finished_outcome() {
  RunOutcome o;
  Measurements& m = o.summary;
  m.put_text("engine", "dem");
  m.put_count("balls", 10);
  m.put_count("coal", 4);
  m.put_number("dt_s", 1e-5);
  m.put_number("simulated_s", 2.5);
  m.put_number("wall_s", 12.345);
  m.put_number("wall_s_per_simulated_s", 4.938);
  m.put_number("particle_steps_per_s", 2.0e6);
  m.put_number("power_W_per_m", 93.0);
  m.put_number("power_kW_full_mill", 558.4);
  m.put_number("bond_power_kW", 571.0);
  m.put_number("torque_balance_rel_error", 0.0012);
  m.put_count("escaped", 2);
  m.put_number("max_overlap_rel", 0.04561);
  return o;
}

const char* const kSummary =
    "millsim run: lab (dem, 10 balls, 4 coal, dt = 1.00e-5 s)\n"
    "  simulated 2.50 s in 12.3 s wall (4.94 wall s per simulated s, 2.00e6 particle-steps/s)\n"
    "  power 93.0 W/m, 558 kW for the full mill (Bond: 571 kW); torque balance error 0.00120\n"
    "  escaped 2, max overlap 0.0456 of the radius; wrote out/lab\n";

struct Report {
  int status;
  std::string out, err;
};

Report report(const RunOutcome& o) {
  std::ostringstream out, err;
  const int status = report_run("lab", o, "out/lab", out, err);
  return {status, out.str(), err.str()};
}

}  // namespace

TEST_CASE("report_run: a finished run prints the summary only and exits 0" * doctest::test_suite("report")) {
  const Report r = report(finished_outcome());
  CHECK(r.status == 0);
  CHECK(r.out == kSummary);
  CHECK(r.err.empty());
}

TEST_CASE("report_run: missing numbers print as nan; the overlap warning goes to stderr" * doctest::test_suite("report")) {
  RunOutcome o;
  o.summary.put_text("engine", "bullet");
  o.summary.put_text("overlap_warning", "ball-ball p99 0.06 > 0.05");
  const Report r = report(o);
  CHECK(r.status == 0);
  CHECK(r.out.rfind("millsim run: lab (bullet, 0 balls, 0 coal, dt = nan s)\n", 0) == 0);
  CHECK(r.out.find("power nan W/m, nan kW for the full mill (Bond: nan kW)") != std::string::npos);
  CHECK(r.err == "millsim run: warning: ball-ball p99 0.06 > 0.05\n");
}

TEST_CASE("report_run: a health-check failure is reported on stderr and exits kExitRun" * doctest::test_suite("report")) {
  RunOutcome o = finished_outcome();
  o.failed = o.partial = true;
  o.failure = "kinetic energy grew 10x in 0.1 s";
  const Report r = report(o);
  CHECK(r.status == 3);
  CHECK(r.out == kSummary);  // no "stopped at" line
  CHECK(r.err == "millsim run: stopped by a health check: kinetic energy grew 10x in 0.1 s\n  (outputs written and marked partial)\n");
}

TEST_CASE("report_run: an interrupted run names the signal, how to continue, and exits 130" * doctest::test_suite("report")) {
  REQUIRE(interrupt_signal() == 0);  // no signal in this process: reported as SIGINT, 128 + 2
  RunOutcome o = finished_outcome();
  o.interrupted = o.partial = true;
  o.checkpoint = "out/lab/checkpoint.msc";
  Report r = report(o);
  CHECK(r.status == 130);
  CHECK(r.out == kSummary);
  CHECK(r.err == "millsim run: interrupted (SIGINT); outputs written and marked partial\n  continue with: millsim run --resume out/lab\n");
  // Without a checkpoint there is nothing to continue from.
  o.checkpoint.clear();
  r = report(o);
  CHECK(r.status == 130);
  CHECK(r.err == "millsim run: interrupted (SIGINT); outputs written and marked partial\n");
}

TEST_CASE("report_run: a run stopped as asked says where (4 digits) and how to continue, exit 0" * doctest::test_suite("report")) {
  RunOutcome o = finished_outcome();
  o.stopped = o.partial = true;
  o.checkpoint = "out/lab/checkpoint.msc";
  o.summary.put_number("stopped_at_s", 1.23456);
  const Report r = report(o);
  CHECK(r.status == 0);
  CHECK(r.out == std::string(kSummary) + "  stopped at t = 1.235 s as asked; continue with: millsim run --resume out/lab\n");
  CHECK(r.err.empty());
}
