// BlockedHistogram: an angular map over a run's statistics window together with the same map in time blocks, so
// that its peak carries errors: the peak angle's standard error from the blocks' peaks, the width's from a
// jackknife over the blocks. The shell maps use it (ShellImpactMap's direct and charge impact energy,
// ShellSensor's vibration energy, ShellVibration's mean square and fourth moment); angles as in
// angular_histogram.h (deg, [0, 360), from C in the rotation direction).
//
// A map is fed with add() through the window; close_block() ends the current block (BlockClock says when).
// Every weight lands in `whole` and in `current`; a closed block moves to `closed`. The parts are public
// members, as plain data, so that an observer can write them to a checkpoint in the order its older
// checkpoints had (ShellImpactMap); save()/restore() write them in the usual order: whole, current, closed.
#pragma once

#include <cmath>
#include <vector>

#include "observe/angular_histogram.h"
#include "util/state_archive.h"

namespace millsim {

/// A peak with its spread over blocks.
struct ShellPeak {
  AngularPeak peak;     ///< of the whole window
  double se_deg = NAN;  ///< standard error of the peak angle from the block peaks (NaN: < 3 blocks). deg
  int blocks = 0;       ///< blocks with a peak
  /// Jackknife standard error of peak.width_deg over the blocks: the width of the map with each block left out
  /// in turn (NaN: < 3 blocks, or a leave-one-out map without a peak). A block's own width is no estimate of
  /// the whole window's (a shorter window's map is noisier, its half-maximum crossings nearer), hence the
  /// jackknife. deg
  double width_se_deg = NAN;
};

/// The peak of an accumulated map and the spread of its block peaks round it.
ShellPeak shell_peak(const AngularHistogram& whole, const std::vector<AngularHistogram>& blocks, double sigma_deg);

struct BlockedHistogram {
  explicit BlockedHistogram(double bin_deg = 1.0) : whole(bin_deg), current(bin_deg) {}

  /// Adds weight at the angle to the whole window's map and to the current block. deg
  void add(double theta_deg, double weight) {
    whole.add(theta_deg, weight);
    current.add(theta_deg, weight);
  }
  /// Ends the current block: it joins `closed` and a new one starts empty.
  void close_block() {
    closed.push_back(current);
    current.clear();
  }
  /// The whole window's peak, smoothed with a Gaussian of sigma_deg, and its errors over the closed blocks (the
  /// open block, shorter than the others, is left out of them).
  ShellPeak peak(double sigma_deg) const { return shell_peak(whole, closed, sigma_deg); }

  /// Checkpoint records: whole, current, then the closed blocks under `closed_key` (save_histograms).
  void save(StateWriter& w, const char* closed_key) const;
  /// Reads what save() wrote; the binning of the closed blocks is whole's.
  void restore(StateReader& r, const char* closed_key);

  AngularHistogram whole;               ///< the statistics window so far
  AngularHistogram current;             ///< the block under way
  std::vector<AngularHistogram> closed; ///< the blocks ended so far, in time order
};

/// When an observer's time blocks end: each block is block_s long, the first starts one step before the first
/// frame of the window. Call once per step (or sample) inside the window, with the step's end time t_s and its
/// length dt_s; true when a block ended with the step before (the caller closes its blocks before adding this
/// step's weights). start_s is NaN until the window starts. s
struct BlockClock {
  double block_s = 0.5;  ///< block length. s
  double start_s = NAN;  ///< start of the block under way (NaN: the window has not started). s

  bool step(double t_s, double dt_s) {
    if (!std::isfinite(start_s)) start_s = t_s - dt_s;
    if (t_s - start_s < block_s - 0.5 * dt_s) return false;
    start_s += block_s;
    return true;
  }
};

}  // namespace millsim
