#include "engine/team_tuner.h"

#include <algorithm>

#include "util/stats.h"

namespace millsim {

TeamTuner::TeamTuner(int threads, bool adaptive) : threads_(std::max(1, threads)), adaptive_(adaptive && threads > 1), team_(threads_) {
  watch_.assign(kWatchSteps, 0.0);
  last_choice_ = threads_;
  if (adaptive_) begin_probe();
}

void TeamTuner::begin_probe() {
  probing_ = true;
  block_ = 0;
  in_block_ = 0;
  probe_full_.clear();
  probe_one_.clear();
  team_ = 1;  // one thread first: its median bounds how long a step on all threads may take
  ++probes_;
}

void TeamTuner::finish_probe() {
  probing_ = false;
  const double full = median(probe_full_), one = median(probe_one_);
  const bool use_full = full <= 1.03 * one;
  team_ = use_full ? threads_ : 1;
  expected_s_ = use_full ? full : one;
  // The same choice again: probe half as often (up to 1/16), since each probe runs the loser too.
  if (team_ != last_choice_) {
    ++switches_;
    backoff_ = 1;
  } else {
    backoff_ = std::min(backoff_ * 2, kMaxBackoff);
  }
  last_choice_ = team_;
  left_ = kExploitSteps * backoff_;
  watch_n_ = 0;
  watch_at_ = 0;
}

void TeamTuner::end_step(bool irregular) {
  if (adaptive_ && !irregular) record_step(std::chrono::duration<double>(Clock::now() - t0_).count());
}

void TeamTuner::record_step(double s) {
  if (!adaptive_) return;
  if (probing_) {
    const bool full = block_ % 2 == 1;
    // A step on all threads far slower than on one and longer than kStallS (a thread descheduled at a
    // barrier waits for a scheduler time slice) ends the probe at once: more would only repeat the loss.
    // Not on the first two steps of the block, and not below kStallS: waking an idle core's thread alone
    // takes a sizeable part of it on a VM (the measured waits: docs/dem.md, "threads"; docs/benchmark.md,
    // "The DEM: threads and the adaptive team").
    if (full && in_block_ >= 2 && !probe_one_.empty() && s > std::max(5 * median(probe_one_), kStallS)) {
      probe_full_.assign(1, s);
      finish_probe();
      return;
    }
    // The first two steps of a block pay for the switch (threads waking, caches); they are not counted.
    if (in_block_ >= 2) (full ? probe_full_ : probe_one_).push_back(s);
    if (++in_block_ == kProbeSteps) {
      in_block_ = 0;
      if (++block_ == 2 * kProbeRounds)
        finish_probe();
      else
        team_ = block_ % 2 == 1 ? threads_ : 1;
    }
    return;
  }
  watch_[watch_at_] = s;
  watch_at_ = (watch_at_ + 1) % kWatchSteps;
  watch_n_ = std::min(watch_n_ + 1, kWatchSteps);
  --left_;
  // On all threads, a load change shows as steps well above what the probe measured: probe again at once
  // (on one thread a slower step is more load, which more threads would not help).
  const bool slowed = team_ == threads_ && watch_n_ == kWatchSteps && watch_at_ == 0 && median(watch_) > 1.3 * expected_s_;
  if (left_ <= 0 || slowed) begin_probe();
}

}  // namespace millsim
