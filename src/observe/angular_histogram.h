// AngularHistogram: weights binned by shell angle theta (deg, [0, 360), the convention of scene.h), with
// circular Gaussian smoothing and the peak of the smoothed density. The shell impact map and the
// synthetic shell sensor use it to find the angle of maximum vibration.
#pragma once

#include <vector>

#include "util/state_archive.h"

namespace millsim {

/// The peak of a smoothed angular density.
struct AngularPeak {
  bool found = false;    ///< false: no weight at all, or the density never falls to half its peak
  double theta_deg = 0;  ///< angle of the maximum (parabolic interpolation between bins), [0, 360). deg
  double width_deg = 0;  ///< full width at half maximum of the peak round theta_deg. deg
  double height = 0;     ///< the density at the peak (units of the weights per degree)
};

class AngularHistogram {
 public:
  /// bin_deg must divide 360 into a whole number of bins.
  explicit AngularHistogram(double bin_deg = 1.0);

  /// Adds weight at the angle (any real angle; it is wrapped into [0, 360)). deg
  void add(double theta_deg, double weight);
  /// Adds another histogram of the same binning.
  void add(const AngularHistogram& other);
  void clear();
  /// Checkpoint records (util/state_archive.h).
  void save(StateWriter& w) const;
  void restore(StateReader& r);

  int bins() const { return int(sum_.size()); }
  double bin_deg() const { return bin_deg_; }
  /// Centre of bin i. deg
  double center_deg(int i) const { return (i + 0.5) * bin_deg_; }
  /// Sum of the weights in each bin.
  const std::vector<double>& sums() const { return sum_; }
  double total() const;

  /// Density per degree, smoothed with a circular Gaussian kernel of standard deviation sigma_deg
  /// (sigma_deg <= 0: the raw density). Units of the weights per degree.
  std::vector<double> smoothed_density(double sigma_deg) const;

 private:
  double bin_deg_;
  std::vector<double> sum_;
};

/// Checkpoint records of a list of histograms (an observer's time blocks): the count under `key`, then each.
void save_histograms(StateWriter& w, const char* key, const std::vector<AngularHistogram>& hs);
/// Reads what save_histograms wrote into `hs`, each of bin_deg; a count above a million fails the reader
/// (a damaged checkpoint, never an allocation of its size).
void restore_histograms(StateReader& r, const char* key, double bin_deg, std::vector<AngularHistogram>& hs);

/// Wraps an angle into [0, 360). deg
double wrap_deg(double theta_deg);

/// The peak of a circular density sampled at bin centres (i + 0.5) * bin_deg: the largest bin, refined by
/// a parabola through it and its two neighbours, and the full width where the density stays at or above
/// half the peak (linear interpolation at the crossings).
AngularPeak find_angular_peak(const std::vector<double>& density, double bin_deg);

}  // namespace millsim
