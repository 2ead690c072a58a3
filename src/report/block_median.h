// Batch means for the median theta_B of a run whose charge may drift.
//
// The study's standard error of a median comes from the landing flights' IQR, which treats the flights as
// independent draws from one distribution. A charge that is still changing over the statistics window
// breaks that: in the resolved study (72 s per fill level) the 15 % fill's median landing moved between
// 12 s blocks far beyond the IQR error of each (docs/study.md, "The resolved study"). The batch-means error
// splits the window into equal blocks of detachment time and takes the spread of the blocks' medians:
// it holds for a drifting or correlated sequence, and is close to the IQR error for a steady one.
#pragma once

#include <string>
#include <vector>

#include "observe/flights_csv.h"

namespace millsim {

struct BlockMedian {
  bool ok = false;              ///< every block holds at least kMinPerBlock landing flights
  std::vector<double> medians;  ///< each block's median theta_B, on the branch [90, 450). deg
  std::vector<int> counts;      ///< landing flights per block
  double mean = 0;              ///< mean of the block medians. deg
  double se = 0;                ///< standard deviation of the block medians / sqrt(blocks). deg
};

/// Fewest landing flights a block may hold.
constexpr int kMinPerBlock = 5;

/// The landing flights of the statistics window (in_window, lands_below_axis) detached in [t_from_s, t_to_s),
/// split into `blocks` equal blocks of detachment time (blocks >= 2).
BlockMedian theta_b_block_median(const std::vector<FlightRow>& rows, double t_from_s, double t_to_s, int blocks);

/// The same read from a run's flights.csv (not ok when the file is absent).
BlockMedian theta_b_block_median(const std::string& flights_csv, double t_from_s, double t_to_s, int blocks);

}  // namespace millsim
