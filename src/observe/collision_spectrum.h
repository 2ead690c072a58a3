// CollisionSpectrum: the impact-energy spectra of every pair type and the power the contacts dissipate,
// over the statistics window (docs/collision_spectrum.md).
//
// Impacts come from the engine (Frame::collisions, recorded when outputs.collision_spectrum is set): a
// contact onset whose normal approach speed v_n is at least outputs.collision_min_speed_m_s. Each one adds to
// two logarithmic histograms of its pair type, one of its normal impact energy 1/2 m* v_n^2 and one of its
// tangential energy 1/2 m* v_t^2 (m* the reduced mass; a wall's partner is the particle's mass). Bins:
// kBinsPerDecade per decade from kMinEnergy to kMaxEnergy; energies outside are counted apart. Rates are per
// second of the window and per kg of the whole charge in the slice.
//
// Dissipation: the engine's per-contact dissipation per pair type (DEM), summed over the window; its sum is
// checked against the drive power of the drum over the same steps, and the change of the charge's kinetic and
// potential energy is reported beside it. An engine that does not split dissipation (Bullet) gets the total
// only, from the balance drive power - d(KE + PE)/dt.
// Writes DIR/collision_spectrum.csv and DIR/collision_spectrum.png (gnuplot, when present).
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "observe/observer.h"

namespace millsim {

class CollisionSpectrum final : public Observer {
 public:
  static constexpr double kMinEnergy = 1e-9;  ///< lower edge of the first bin. J
  static constexpr double kMaxEnergy = 1e2;   ///< upper edge of the last bin. J
  static constexpr int kBinsPerDecade = 10;
  static constexpr int kBins = 110;  ///< 11 decades

  /// Lower edge of bin b (b = kBins: the upper edge of the last bin). J
  static double bin_edge_J(int b);
  /// Bin of energy e: -1 below kMinEnergy (zero included), kBins at or above kMaxEnergy. J
  static int bin_of(double e_J);

  /// Throws InputError naming outputs.collision_spectrum when the engine records no collisions.
  void begin(const RunContext& ctx, const Frame& initial) override;
  void observe(const Frame& f) override;
  void finish(Measurements& summary, bool partial) override;
  bool checkpointable() const override { return true; }
  void save(StateWriter& w) const override;
  void resume(const RunContext& ctx, const Frame& f, StateReader& r) override;

  /// One energy histogram of one pair type.
  struct Histogram {
    std::vector<std::int64_t> count = std::vector<std::int64_t>(kBins, 0);  ///< impacts per bin
    std::vector<double> energy_J = std::vector<double>(kBins, 0.0);         ///< their summed energy. J
    std::int64_t below = 0, above = 0;                                      ///< impacts outside the bins
    double below_J = 0, above_J = 0;                                        ///< their energy. J
    void add(double e_J);
  };
  const Histogram& normal(PairType t) const { return normal_[size_t(t)]; }
  const Histogram& tangential(PairType t) const { return tangential_[size_t(t)]; }
  /// Impacts counted in the window (all pair types).
  std::int64_t impacts() const;
  /// Energy dissipated by pair type t in the window (0 when the engine does not split it). J
  double dissipated_J(PairType t) const { return dissipated_[size_t(t)]; }
  /// Dissipated power: the contacts' sum (engine splits it) or the balance drive - d(KE + PE)/dt. W
  double dissipation_W() const;
  /// Mean drive power of the drum over the window's steps (drum torque x drum speed). W
  double drive_power_W() const { return window_s_ > 0 ? drive_J_ / window_s_ : 0.0; }
  /// Mean rate of change of the charge's kinetic + potential energy over the window. W
  double energy_change_W() const { return window_s_ > 0 && window_open_ ? (energy_last_J_ - energy_open_J_) / window_s_ : 0.0; }
  double window_s() const { return window_s_; }

 private:
  const Scene* scene_ = nullptr;
  std::string dir_;
  double min_speed_ = 0;       // m/s
  double charge_mass_kg_ = 0;  // kg
  bool split_ = false;         // the engine measures dissipation per contact
  std::array<Histogram, kPairTypeCount> normal_, tangential_;
  std::array<double, kPairTypeCount> dissipated_{};  // J
  bool window_open_ = false;
  double window_s_ = 0, drive_J_ = 0;  // s, J
  double energy_last_J_ = 0;           // kinetic + potential energy of the last frame. J
  double energy_open_J_ = 0;           // the same at the window's start. J
};

}  // namespace millsim
