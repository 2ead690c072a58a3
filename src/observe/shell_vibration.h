// ShellVibration: the paper's measurand simulated. The charge's contact forces on the shell drive an elastic
// model of it (observe/shell_modes.h, observe/shell_load.h); accelerometers on the shell read its radial
// acceleration, which is band-passed (util/band_filter.h) and its mean square binned by each sensor's angle in
// the fixed frame: the angle of maximum vibration, `theta_peak_vibration_deg`, as a sensor on a turning mill
// would give it (docs/vibration.md).
//
// Every engine step adds the step's shell contacts (staves and lifters; end walls are the heads, not the
// shell) to the load grid as radial impulses on the shell (the reaction to the particle's normal and friction
// impulse, its component along the outward radius at the contact point). Every sample interval (a whole number
// of engine steps, the nearest to 1 / sample_rate_hz) the grid is projected on the modes as a force held over the
// interval and the modes are advanced exactly. The sensors sit at shell angles k 360 / n (k = 0 .. n-1; sensor 0
// on the material line at C when the drum starts) at the slice's axial centre, and turn with the shell.
// Statistics (the map, its block peaks, the spectra) over the run's statistics window; the signal file holds
// the first `signal_s` of it.
// Files: shell_vibration.csv (signal), shell_vibration_psd.csv (spectra), shell_vibration_map.csv (RMS by angle).
#pragma once

#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "observe/angular_histogram.h"
#include "observe/blocked_histogram.h"
#include "observe/observer.h"
#include "observe/shell_load.h"
#include "observe/shell_modes.h"
#include "util/band_filter.h"
#include "util/output.h"
#include "util/welch_psd.h"

namespace millsim {

/// The sensors and their processing.
struct ShellVibrationSettings {
  ShellStructure shell;                          ///< the shell's structure and the modes kept
  VibrationLoad load = VibrationLoad::Slice;   ///< where along the mill the slice's load acts
  double slice_centre_m = -1;                    ///< the slice's centre from a head (< 0: mid-length). m
  double sample_rate_hz = 0;                     ///< samples per second (0: 2.5 x the ceiling). Hz
  int sensors = 8;                               ///< accelerometers equally spaced round the shell
  double band_low_hz = 100;                      ///< band-pass lower corner. Hz
  double band_high_hz = 800;                     ///< band-pass upper corner. Hz
  double bin_deg = 1.0;                          ///< angular bin of the RMS map. deg
  double smoothing_sigma_deg = 3.0;              ///< Gaussian smoothing of the map. deg
  double block_s = 0.5;                          ///< block length for the peak's standard error. s
  double signal_s = 1.0;                         ///< length of the signal written to shell_vibration.csv. s
  int psd_segment = 4096;                        ///< samples per Welch segment of the spectra
};

/// The settings of a scene's [mill.shell] and [outputs.vibration]: the shell's mid-surface radius is the mill's
/// inner radius plus half the wall (the liner counted as mass only), its length the mill's.
ShellVibrationSettings shell_vibration_settings(const Scene& scene);

/// The angles shell_vibration.png marks on its map (NaN: not marked). deg, from C in the rotation direction
struct ShellFigureMarks {
  double vibration_peak_deg = NAN;     ///< theta_peak_vibration_deg. deg
  double theory_deg = NAN;             ///< the theory's theta at the scene's fill level. deg
  double theta_b_deg = NAN;            ///< the tracker's median theta_B. deg
  double shell_impact_peak_deg = NAN;  ///< the shell impact-energy map's peak. deg
};

/// shell_vibration.png in `dir` from the run's shell_vibration{,_psd,_map}.csv (its script shell_vibration.gp
/// beside it): sensor 0's signal, the sensors' mean spectrum with the band shaded, and the RMS map with the
/// marks. Without gnuplot, or when it fails, a note on stderr: the run's other outputs do not depend on it.
void plot_shell_vibration(const std::string& dir, const ShellVibrationSettings& s, const ShellFigureMarks& marks);

class ShellVibration final : public Observer {
 public:
  explicit ShellVibration(ShellVibrationSettings s) : s_(std::move(s)) {}
  /// Throws InputError (naming outputs.vibration's keys) when the engine's step or the sample rate cannot carry
  /// the modes below the ceiling (the sample interval must be at most 1 / (2 ceiling)), or the band does not lie
  /// between 0 and the ceiling.
  static void check_step(const ShellVibrationSettings& s, double dt_s);
  /// Engine steps per sample interval at step dt_s.
  static int steps_per_sample(const ShellVibrationSettings& s, double dt_s);

  void begin(const RunContext& ctx, const Frame& initial) override;
  void observe(const Frame& f) override;
  FrameParts reads(const Frame&) const override { return FrameParts::balls; }
  void finish(Measurements& summary, bool partial) override;
  /// Draws shell_vibration.png (a finished run with spectra), marking the tracker's theta_B and the impact
  /// map's peak from the summary.
  void after_finish(const Measurements& summary, bool partial) override;
  bool checkpointable() const override { return true; }
  void save(StateWriter& w) const override;
  void resume(const RunContext& ctx, const Frame& f, StateReader& r) override;

  /// The band-passed mean-square acceleration by the sensors' fixed-frame angle: sums of y^2 dt. (m/s^2)^2 s
  const AngularHistogram& energy() const { return energy_.whole; }
  ShellPeak peak() const;
  /// The band-passed fourth moment by angle, sums of y^4 dt ((m/s^2)^4 s): it weights the shell's transients (an
  /// impact's ring) above the steady in-band level of a bed's rolling contacts, as a kurtosis does. Its peak
  /// is theta_peak_vibration4_deg (docs/vibration.md, "The peak's width").
  const AngularHistogram& fourth_moment() const { return moment4_.whole; }
  ShellPeak peak4() const;
  const ShellModes& modes() const { return *modes_; }

 private:
  void sample(const Frame& f);
  ShellVibrationSettings s_;
  const Scene* scene_ = nullptr;
  std::string dir_;
  std::unique_ptr<ShellModes> modes_;
  std::unique_ptr<ModalResponse> response_;
  std::unique_ptr<ShellLoad> load_;
  int steps_per_sample_ = 1;
  double sample_dt_s_ = 0;
  int steps_in_sample_ = 0;
  std::vector<double> force_;                    // modal forces of the last interval. N
  std::vector<std::vector<double>> sensor_shape_;  // per sensor: each mode's shape at the sensor
  std::vector<BandFilter> filters_;
  std::vector<WelchPsd> psd_;
  BlockedHistogram energy_;                      // y^2 dt by angle. (m/s^2)^2 s
  BlockedHistogram moment4_;                     // y^4 dt by angle. (m/s^2)^4 s
  BlockClock clock_;
  double window_s_ = 0, signal_t0_ = NAN;        // statistics window covered; start of the written signal. s
  double sum_raw2_ = 0, sum_band2_ = 0;          // over the window, all sensors: sums of a^2 dt and y^2 dt
  bool have_spectra_ = false;                    // finish() wrote shell_vibration_psd.csv with spectra in it
  std::unique_ptr<AtomicFile> csv_;
};

}  // namespace millsim
