// OverlapHistogram: how deep the contacts of a step overlap, per pair type, as a fraction of the smaller
// radius of each contact (engine/frame.h carries one for the last step; observe/overlap_meter.h sums them
// over a run's statistics window into medians, 99th percentiles and maxima).
//
// Bins: each octave from 2^kLowestOctave up is cut into kSubBins equal parts (the top three bits of the
// double's mantissa), so a bin's upper edge is 9/8 to 16/15 of its lower one; bin 0 holds everything
// shallower, the last everything deeper. A quantile read off the bins is good to about 6 % of its value
// (half a bin, interpolated geometrically within it); the maxima are kept exactly. Counts are integers,
// so the sum of the threads' histograms does not depend on how many threads there were.
#pragma once

#include <array>
#include <bit>
#include <cstdint>

#include "scene/scene.h"

namespace millsim {

struct OverlapHistogram {
  static constexpr int kSubBins = 8;         ///< bins per octave
  static constexpr int kLowestOctave = -14;  ///< bin 1 starts at 2^-14 = 6.1e-5 of the radius
  static constexpr int kOctaves = 17;        ///< up to 2^3 = 8 radii
  static constexpr int kBins = kOctaves * kSubBins + 2;

  /// Contact-steps per bin and pair type (a contact touching during n steps counts n times).
  std::array<std::array<std::uint32_t, kBins>, kPairTypeCount> counts{};
  /// Deepest overlap of each pair type, / the smaller radius. 1
  std::array<double, kPairTypeCount> max_rel{};

  /// The bin of a relative overlap rel > 0 (from its exponent and top mantissa bits: no logarithm, no branch).
  static int bin(double rel) {
    const std::uint64_t b = std::bit_cast<std::uint64_t>(rel);
    const int octave = int(b >> 52) - 1023 - kLowestOctave;
    const int k = octave * kSubBins + int((b >> 49) & 7) + 1;
    return k < 0 ? 0 : (k > kBins - 1 ? kBins - 1 : k);
  }
  /// Lower and upper edge of bin k (bin 0: from 0; the last: up to infinity). 1
  static double lower_edge(int k);
  static double upper_edge(int k);

  /// One touching contact of pair type t overlapping by rel (> 0) of its smaller radius.
  void add(PairType t, double rel) {
    const int i = static_cast<int>(t);
    ++counts[i][bin(rel)];
    max_rel[i] = rel > max_rel[i] ? rel : max_rel[i];
  }
  /// Adds another histogram (a thread's, a step's).
  void merge(const OverlapHistogram& o);
  void clear() { *this = OverlapHistogram{}; }
  /// Contact-steps of pair type t.
  std::uint64_t total(PairType t) const;
};

/// Sums of OverlapHistogram over many steps, with 64-bit counts (a long run has more than 2^32 contact-steps).
struct OverlapTally {
  std::array<std::array<std::uint64_t, OverlapHistogram::kBins>, kPairTypeCount> counts{};
  std::array<double, kPairTypeCount> max_rel{};  ///< 1

  void add(const OverlapHistogram& h);
  std::uint64_t total(PairType t) const;
  /// The q-quantile (0 < q < 1) of pair type t's overlaps, interpolated geometrically within its bin; NaN
  /// without contacts. A quantile in the last bin is the maximum. 1
  double quantile(PairType t, double q) const;
};

}  // namespace millsim
