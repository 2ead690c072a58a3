// ShellSensor: synthetic accelerometers fixed on the mill shell, for the peak-angle method of the paper's
// Part II run on simulated data.
//
// `sensors` sensors sit equally spaced round the shell (at shell-frame angles k 360/n, k = 0 .. n-1, sensor
// 0 at C when the drum starts) and go round with it; each sees the whole slice length. Its raw signal is
// the normal contact force of the particles on the shell near it,
//   F_k(t) = sum over shell contacts of exp(-(s / reach_m)^2 / 2) J_n / dt      (N)
// with s the arc length between the contact and the sensor. The stated response: the reading is taken as
// proportional to F_k passed through a first-order high-pass of corner highpass_hz, which removes the slowly
// varying weight of the charge as the sensor passes under it and keeps the impacts (the shell's own
// structural resonance lies above any DEM step rate used here and is not modelled). Over the statistics
// window the vibration energy sum y_k^2 dt of every sensor is binned by the sensor's angle in the fixed
// frame; the sensors sweep every angle equally often, so the map's peak (smoothed, as in ShellImpactMap) is
// the angle of maximum vibration that a shell-mounted accelerometer would report.
// Writes DIR/shell_sensor.csv (sensor 0 every step) and DIR/shell_sensor_map.csv.
#pragma once

#include <memory>
#include <vector>

#include "observe/angular_histogram.h"
#include "observe/blocked_histogram.h"
#include "observe/observer.h"
#include "util/output.h"

namespace millsim {

struct ShellSensorSettings {
  int sensors = 36;       ///< sensors equally spaced round the shell
  double reach_m = 0.10;  ///< standard deviation of a sensor's sensitivity along the shell. m
  /// Corner of the first-order high-pass response. Hz. 150 Hz keeps the impacts and drops the slowly
  /// varying bed load (a 20 Hz corner put the fill-0 paper slice's peak under the bed where the lifters enter
  /// it, 150 Hz beside the direct-impact peak: docs/shell_impacts.md). It must lie below the Nyquist
  /// frequency 1 / (2 dt) of the engine's step.
  double highpass_hz = 150.0;
  double bin_deg = 1.0;              ///< angular bin of the map. deg
  double smoothing_sigma_deg = 3.0;  ///< Gaussian smoothing of the map. deg
  double block_s = 0.5;              ///< block length for the standard error of the peak angle. s
};

class ShellSensor final : public Observer {
 public:
  explicit ShellSensor(ShellSensorSettings s = {}) : s_(s) {}
  /// Throws InputError when the engine's step cannot carry the sensor's response (its Nyquist frequency
  /// 1 / (2 dt) is not above the high-pass corner).
  static void check_step(const ShellSensorSettings& s, double dt_s);
  void begin(const RunContext& ctx, const Frame& initial) override;
  void observe(const Frame& f) override;
  void finish(Measurements& summary, bool partial) override;
  bool checkpointable() const override { return true; }
  void save(StateWriter& w) const override;
  void resume(const RunContext& ctx, const Frame& f, StateReader& r) override;

  /// Vibration energy sum y^2 dt by the sensors' fixed-frame angle. N^2 s
  const AngularHistogram& vibration() const { return energy_.whole; }
  ShellPeak peak() const;

 private:
  ShellSensorSettings s_;
  const Scene* scene_ = nullptr;
  std::string dir_;
  std::unique_ptr<AtomicFile> csv_;
  std::vector<double> force_, prev_force_, y_;  // per sensor: raw force this and last step, filtered. N
  bool started_ = false;
  BlockedHistogram energy_{1};
  BlockClock clock_;
  double window_s_ = 0;  // statistics window covered. s
};

}  // namespace millsim
