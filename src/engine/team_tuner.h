// TeamTuner: how many OpenMP threads an engine's loops run with (the DEM's, Bullet's solver sweeps), chosen by measuring the steps.
//
// The engine's state does not depend on the thread count (DemEngine; Bullet's DomainSolver), so the team may change from
// step to step without changing a single bit of the result; only the wall time changes. On an idle
// machine all threads win; when another process takes a core, every barrier of a multi-thread step waits
// for a thread the kernel has descheduled (a step then costs a scheduler time slice, many times its own
// work; docs/dem.md, "threads", has the times), and one thread wins by far. The tuner finds out which holds now:
//   probe:   blocks of kProbeSteps steps alternating one thread and the full team (kProbeRounds each);
//            the median step time of each decides (the full team wins ties within 3 %); a counted step
//            on the full team slower than 5 x the one-thread median and kStallS ends the probe there (one
//            thread wins);
//   exploit: kExploitSteps steps with the winner (twice as many after each probe that confirms it, up to
//            kMaxBackoff times), and on all threads watching the median of the last kWatchSteps steps:
//            past 1.3 x the probe's median the load has changed, and it probes again at once.
// A probe costs kProbeRounds x kProbeSteps steps at the slower choice per exploit phase, <= 1.5 %.
#pragma once

#include <chrono>
#include <vector>

namespace millsim {

class TeamTuner {
 public:
  /// threads >= 1 (the most the engine may use); adaptive = false always uses all of them.
  TeamTuner(int threads, bool adaptive);

  /// Threads for the next step.
  int team() const { return team_; }
  /// Call before and after each timed step. A step that rebuilt the engine's lists (`irregular`) costs
  /// several ordinary steps on any team: it is not compared (it neither counts in a probe nor ends one).
  void start_step() { t0_ = Clock::now(); }
  void end_step(bool irregular = false);
  /// What end_step does with a step that took `seconds` (s): for tests, which feed made-up times.
  void record_step(double seconds);
  /// How often the choice changed from one exploit phase to the next, and how many probes ran.
  long switches() const { return switches_; }
  long probes() const { return probes_; }

  static constexpr int kProbeSteps = 16;  ///< steps per probe block (the first two are not counted)
  static constexpr int kProbeRounds = 2;  ///< blocks per candidate in a probe
  static constexpr int kExploitSteps = 2048;
  static constexpr int kWatchSteps = 64;
  static constexpr int kMaxBackoff = 16;
  static constexpr double kStallS = 2e-3;  ///< a probe step on all threads this long (and 5 x one thread's) ends the probe. s  ///< most exploit
                                           ///< lengths between probes when the choice holds

 private:
  using Clock = std::chrono::steady_clock;
  void begin_probe();
  void finish_probe();

  int threads_ = 1;
  bool adaptive_ = false;
  int team_ = 1;
  Clock::time_point t0_;
  // Probe: block index (even: one thread, odd: all), steps done in the block, step times per candidate. s
  bool probing_ = false;
  int block_ = 0, in_block_ = 0;
  std::vector<double> probe_full_, probe_one_;
  // Exploit: steps left, the winner's probe median (s) and the last step times (s, ring).
  int left_ = 0;
  double expected_s_ = 0;
  std::vector<double> watch_;
  int watch_at_ = 0, watch_n_ = 0;
  int last_choice_ = 0, backoff_ = 1;
  long switches_ = 0, probes_ = 0;
};

}  // namespace millsim
