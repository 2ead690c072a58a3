// ShellModes: the mill shell as an elastic thin cylinder, by modal superposition (docs/vibration.md).
//
// A steel tube of radius a, length L and wall h, simply supported at both ends (the heads: radial and
// circumferential displacement zero, free to rotate), carrying the liner and lifters as mass only. Its radial
// displacement is a sum of flexural modes
//   w(x, phi, t) = sum_mn q_mn(t) sin(m pi x / L) {cos, sin}(n phi),   m = 1, 2, ...;  n = 0, 1, ...
// (x from one head, phi the shell's own angle, measured in the rotation direction from the material line that
// was at the bottom point C when the drum started). The frequencies are Donnell-Mushtari's lowest, radial
// branch for simply supported ends (Soedel, Vibrations of Shells and Plates, 3rd ed., sec. 5.7, with the
// in-plane inertia neglected):
//   omega_mn^2 = E / (rho_s (1 - nu^2) a^2) [ (1 - nu^2) lam^4 / (lam^2 + n^2)^2 + k (lam^2 + n^2)^2 ] * rho_s h / mu,
//   lam = m pi a / L,  k = h^2 / (12 a^2),  mu = rho_s h + liner mass per area,
// each mode a damped oscillator  M q'' + 2 zeta omega M q' + omega^2 M q = F(t),  M = mu a L pi / 2 (n >= 1;
// twice that for n = 0), F the projection of the radial load on the mode's shape. Every mode with a frequency
// below the ceiling is kept: m up to where the lowest n passes the ceiling, n both cos and sin.
// ModalResponse advances the modes exactly for a force held constant over each sample interval (zero-order
// hold): the response to a given force history does not depend on the engine's step, only on the sampling.
#pragma once

#include <vector>

namespace millsim {

/// The shell's structure and the modes to keep.
struct ShellStructure {
  double radius_m = 1.75;             ///< mid-surface radius a. m
  double length_m = 6.0;              ///< length between the heads L. m
  double thickness_m = 0.035;         ///< wall thickness h. m
  double modulus_Pa = 2.06e11;        ///< Young's modulus E of the shell steel. Pa
  double poisson = 0.3;               ///< Poisson's ratio nu. 1
  double density_kg_m3 = 7850.0;      ///< density rho_s of the shell steel. kg/m^3
  double added_mass_kg_m2 = 470.0;    ///< liner and lifters per area of shell, mass only. kg/m^2
  double damping_ratio = 0.02;        ///< modal damping ratio zeta, the same for every mode. 1
  double ceiling_hz = 2000.0;         ///< highest modal frequency kept. Hz
};

/// One mode: its wave numbers, orientation, circular frequency and modal mass.
struct ShellMode {
  int m = 1;              ///< axial half-waves between the heads
  int n = 0;              ///< circumferential waves
  bool sine = false;      ///< sin(n phi) orientation (n >= 1), else cos(n phi)
  double omega_rad_s = 0; ///< undamped circular frequency. rad/s
  double mass_kg = 0;     ///< modal mass, the integral of mu shape^2 over the shell. kg
};

class ShellModes {
 public:
  /// All modes below s.ceiling_hz. Throws InputError (naming `where`, the scene key prefix) when the structure
  /// is not a thin shell (h / a > 0.1) or no mode lies below the ceiling.
  explicit ShellModes(const ShellStructure& s, const char* where = "mill.shell");

  /// Donnell-Mushtari's radial frequency of wave numbers (m, n) (see above). rad/s
  static double donnell_omega(const ShellStructure& s, int m, int n);
  /// Mass per area of the vibrating wall, rho_s h + the liner's. kg/m^2
  static double areal_mass(const ShellStructure& s) { return s.density_kg_m3 * s.thickness_m + s.added_mass_kg_m2; }

  const ShellStructure& structure() const { return s_; }
  const std::vector<ShellMode>& modes() const { return modes_; }
  int max_m() const { return max_m_; }  ///< largest axial wave number kept
  int max_n() const { return max_n_; }  ///< largest circumferential wave number kept

  /// The mode's shape at axial position x (from a head, m) and shell angle phi (rad).
  static double shape(const ShellMode& mode, double length_m, double x_m, double phi_rad);
  /// The axial factors sin(m pi x / L), m = 0 .. max_m, into `ax` (by recurrence: one sine and cosine).
  void axial_factors(double x_m, std::vector<double>& ax) const;
  /// cos(n phi) and sin(n phi), n = 0 .. max_n, into `cn` and `sn` (by recurrence).
  void angular_factors(double phi_rad, std::vector<double>& cn, std::vector<double>& sn) const;
  /// sum_i c_i shape_i(x, phi) for coefficients c (one per mode), with the factors of axial_factors and
  /// angular_factors.
  double modal_sum(const std::vector<double>& c, const std::vector<double>& ax, const std::vector<double>& cn,
                   const std::vector<double>& sn) const;

 private:
  ShellStructure s_;
  std::vector<ShellMode> modes_;
  int max_m_ = 0, max_n_ = 0;
};

/// The modal coordinates of a ShellModes, advanced exactly over sample intervals of constant force.
class ModalResponse {
 public:
  ModalResponse(const ShellModes& modes, double sample_dt_s);

  /// Advances every mode by one sample interval under the modal forces `force_N` (one per mode, held constant
  /// over the interval). After it, q, v and a are the values at the interval's end.
  void step(const std::vector<double>& force_N);

  const std::vector<double>& displacement_m() const { return q_; }    ///< q_mn. m
  const std::vector<double>& velocity_m_s() const { return v_; }      ///< q_mn'. m/s
  const std::vector<double>& acceleration_m_s2() const { return a_; } ///< q_mn''. m/s^2
  double sample_dt_s() const { return dt_; }

  /// Radial displacement (outward), velocity and acceleration of the shell at (x, phi): the modal sums. m, m/s^2
  double radial_displacement_m(double x_m, double phi_rad) const { return modal_sum(q_, x_m, phi_rad); }
  double radial_acceleration_m_s2(double x_m, double phi_rad) const { return modal_sum(a_, x_m, phi_rad); }

  /// The modal state for a checkpoint, and back (sizes must match the modes).
  std::vector<double> state() const;
  void set_state(const std::vector<double>& s);

 private:
  double modal_sum(const std::vector<double>& c, double x_m, double phi_rad) const;
  const ShellModes& modes_;
  mutable std::vector<double> ax_, cn_, sn_;  // scratch for modal_sum
  double dt_;
  // Per mode: the exact transition over dt of the free oscillator (p11 p12 / p21 p22), 2 zeta omega, omega^2, 1/M.
  std::vector<double> p11_, p12_, p21_, p22_, c_, k_, inv_m_;
  std::vector<double> q_, v_, a_;
};

}  // namespace millsim
