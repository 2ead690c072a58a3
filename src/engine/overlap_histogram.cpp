#include "engine/overlap_histogram.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace millsim {

double OverlapHistogram::lower_edge(int k) {
  if (k <= 0) return 0.0;
  // Octave (k - 1) / 8 above 2^kLowestOctave, and an eighth of it per sub-bin (the mantissa's top bits).
  const int octave = (k - 1) / kSubBins, sub = (k - 1) % kSubBins;
  return std::ldexp(1.0 + double(sub) / kSubBins, kLowestOctave + octave);
}

double OverlapHistogram::upper_edge(int k) {
  if (k >= kBins - 1) return std::numeric_limits<double>::infinity();
  return lower_edge(k + 1);
}

void OverlapHistogram::merge(const OverlapHistogram& o) {
  for (int t = 0; t < kPairTypeCount; ++t) {
    for (int k = 0; k < kBins; ++k) counts[t][k] += o.counts[t][k];
    max_rel[t] = std::max(max_rel[t], o.max_rel[t]);
  }
}

std::uint64_t OverlapHistogram::total(PairType t) const {
  std::uint64_t n = 0;
  for (const auto c : counts[static_cast<int>(t)]) n += c;
  return n;
}

void OverlapTally::add(const OverlapHistogram& h) {
  for (int t = 0; t < kPairTypeCount; ++t) {
    for (int k = 0; k < OverlapHistogram::kBins; ++k) counts[t][k] += h.counts[t][k];
    max_rel[t] = std::max(max_rel[t], h.max_rel[t]);
  }
}

std::uint64_t OverlapTally::total(PairType t) const {
  std::uint64_t n = 0;
  for (const auto c : counts[static_cast<int>(t)]) n += c;
  return n;
}

double OverlapTally::quantile(PairType t, double q) const {
  const auto& c = counts[static_cast<int>(t)];
  const std::uint64_t n = total(t);
  if (n == 0) return std::numeric_limits<double>::quiet_NaN();
  const double target = q * double(n);
  double below = 0;
  for (int k = 0; k < OverlapHistogram::kBins; ++k) {
    if (c[k] == 0 || below + double(c[k]) < target) {
      below += double(c[k]);
      continue;
    }
    const double f = (target - below) / double(c[k]);  // how far into the bin the quantile lies
    const double hi = std::min(OverlapHistogram::upper_edge(k), max_rel[static_cast<int>(t)]);
    if (k == 0) return f * hi;
    if (k == OverlapHistogram::kBins - 1) return max_rel[static_cast<int>(t)];
    const double lo = OverlapHistogram::lower_edge(k);
    return hi > lo ? lo * std::pow(hi / lo, f) : hi;
  }
  return max_rel[static_cast<int>(t)];
}

}  // namespace millsim
