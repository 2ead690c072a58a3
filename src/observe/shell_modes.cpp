#include "observe/shell_modes.h"

#include <cmath>
#include <numbers>
#include <string>

#include "util/error.h"

namespace millsim {
namespace {

constexpr double kPi = std::numbers::pi;

std::string num(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.4g", v);
  return b;
}

/// sqrt(E / (rho_s (1 - nu^2) a^2) * rho_s h / mu): the scale that turns Donnell's dimensionless Omega into rad/s.
double omega_scale(const ShellStructure& s) {
  const double rho_h = s.density_kg_m3 * s.thickness_m;
  return std::sqrt(s.modulus_Pa / (s.density_kg_m3 * (1 - s.poisson * s.poisson) * s.radius_m * s.radius_m) * rho_h /
                   ShellModes::areal_mass(s));
}

}  // namespace

double ShellModes::donnell_omega(const ShellStructure& s, int m, int n) {
  const double lam = m * kPi * s.radius_m / s.length_m;
  const double k = s.thickness_m * s.thickness_m / (12 * s.radius_m * s.radius_m);
  const double l2n2 = lam * lam + double(n) * n;
  const double omega2 = (1 - s.poisson * s.poisson) * std::pow(lam, 4) / (l2n2 * l2n2) + k * l2n2 * l2n2;
  return omega_scale(s) * std::sqrt(omega2);
}

double ShellModes::shape(const ShellMode& mode, double length_m, double x_m, double phi_rad) {
  const double ax = std::sin(mode.m * kPi * x_m / length_m);
  return ax * (mode.sine ? std::sin(mode.n * phi_rad) : std::cos(mode.n * phi_rad));
}

void ShellModes::axial_factors(double x_m, std::vector<double>& ax) const {
  ax.resize(max_m_ + 1);
  const double t = kPi * x_m / s_.length_m;
  const double c2 = 2 * std::cos(t);
  ax[0] = 0;
  if (max_m_ >= 1) ax[1] = std::sin(t);
  for (int m = 2; m <= max_m_; ++m) ax[m] = c2 * ax[m - 1] - ax[m - 2];  // sin((m) t) = 2 cos t sin((m-1) t) - sin((m-2) t)
}

void ShellModes::angular_factors(double phi_rad, std::vector<double>& cn, std::vector<double>& sn) const {
  cn.resize(max_n_ + 1), sn.resize(max_n_ + 1);
  const double c = std::cos(phi_rad), s = std::sin(phi_rad);
  cn[0] = 1, sn[0] = 0;
  for (int n = 1; n <= max_n_; ++n) {  // rotation by phi: exact to rounding, no drift worth a sine at n <= a few hundred
    cn[n] = cn[n - 1] * c - sn[n - 1] * s;
    sn[n] = sn[n - 1] * c + cn[n - 1] * s;
  }
}

double ShellModes::modal_sum(const std::vector<double>& c, const std::vector<double>& ax, const std::vector<double>& cn,
                             const std::vector<double>& sn) const {
  double sum = 0;
  for (size_t i = 0; i < modes_.size(); ++i) {
    const ShellMode& md = modes_[i];
    sum += c[i] * ax[md.m] * (md.sine ? sn[md.n] : cn[md.n]);
  }
  return sum;
}

ShellModes::ShellModes(const ShellStructure& s, const char* where) : s_(s) {
  const std::string w(where);
  if (!(s.thickness_m > 0) || s.thickness_m > 0.1 * s.radius_m)
    throw InputError(w + ".thickness_m: " + num(s.thickness_m) + " m is not a thin shell of radius " + num(s.radius_m) +
                     " m; allowed: 0 < thickness <= radius / 10");
  if (!(s.damping_ratio >= 0) || !(s.damping_ratio < 1))
    throw InputError(w + ".damping_ratio: " + num(s.damping_ratio) + "; allowed: 0 <= value < 1 (an underdamped mode)");
  const double target = 2 * kPi * s.ceiling_hz;
  const double k = s.thickness_m * s.thickness_m / (12 * s.radius_m * s.radius_m);
  const double scale = omega_scale(s);
  const double mu = areal_mass(s);
  // omega_mn >= scale sqrt(k) n^2 (the bending term at lam = 0) and grows with m at fixed n: the scan stops at
  // the first n whose bending term alone passes the ceiling, and at the first m with no mode below it.
  for (int m = 1;; ++m) {
    bool any = false;
    for (int n = 0; scale * std::sqrt(k) * double(n) * n <= target; ++n) {
      const double om = donnell_omega(s, m, n);
      if (om > target) continue;
      any = true;
      const double mass = mu * s.radius_m * s.length_m * kPi / 2 * (n == 0 ? 2 : 1);
      modes_.push_back({m, n, false, om, mass});
      if (n > 0) modes_.push_back({m, n, true, om, mass});
      max_m_ = std::max(max_m_, m);
      max_n_ = std::max(max_n_, n);
    }
    if (!any) break;
  }
  if (modes_.empty())
    throw InputError(w + ".ceiling_hz: " + num(s.ceiling_hz) + " Hz lies below the shell's lowest mode (" +
                     num(donnell_omega(s, 1, 2) / (2 * kPi)) + " Hz for m = 1, n = 2); allowed: a higher ceiling");
}

ModalResponse::ModalResponse(const ShellModes& modes, double sample_dt_s) : modes_(modes), dt_(sample_dt_s) {
  const size_t n = modes.modes().size();
  p11_.resize(n), p12_.resize(n), p21_.resize(n), p22_.resize(n), c_.resize(n), k_.resize(n), inv_m_.resize(n);
  q_.assign(n, 0.0), v_.assign(n, 0.0), a_.assign(n, 0.0);
  const double z = modes.structure().damping_ratio;
  for (size_t i = 0; i < n; ++i) {
    const double w = modes.modes()[i].omega_rad_s;
    const double wd = w * std::sqrt(1 - z * z);
    const double e = std::exp(-z * w * dt_), c = std::cos(wd * dt_), s = std::sin(wd * dt_);
    p11_[i] = e * (c + z * w / wd * s);
    p12_[i] = e * s / wd;
    p21_[i] = -e * w * w / wd * s;
    p22_[i] = e * (c - z * w / wd * s);
    c_[i] = 2 * z * w;
    k_[i] = w * w;
    inv_m_[i] = 1 / modes.modes()[i].mass_kg;
  }
}

void ModalResponse::step(const std::vector<double>& force_N) {
  for (size_t i = 0; i < q_.size(); ++i) {
    // Exact for a constant force: about the static deflection f / omega^2 the mode swings freely.
    const double f = force_N[i] * inv_m_[i];
    const double qs = f / k_[i];
    const double dq = q_[i] - qs, v = v_[i];
    q_[i] = qs + p11_[i] * dq + p12_[i] * v;
    v_[i] = p21_[i] * dq + p22_[i] * v;
    a_[i] = f - c_[i] * v_[i] - k_[i] * q_[i];
  }
}

double ModalResponse::modal_sum(const std::vector<double>& c, double x_m, double phi_rad) const {
  modes_.axial_factors(x_m, ax_);
  modes_.angular_factors(phi_rad, cn_, sn_);
  return modes_.modal_sum(c, ax_, cn_, sn_);
}

std::vector<double> ModalResponse::state() const {
  std::vector<double> s(q_);
  s.insert(s.end(), v_.begin(), v_.end());
  s.insert(s.end(), a_.begin(), a_.end());
  return s;
}

void ModalResponse::set_state(const std::vector<double>& s) {
  const size_t n = q_.size();
  if (s.size() != 3 * n) throw InputError("shell vibration state: " + std::to_string(s.size()) + " values for " + std::to_string(n) + " modes");
  q_.assign(s.begin(), s.begin() + n);
  v_.assign(s.begin() + n, s.begin() + 2 * n);
  a_.assign(s.begin() + 2 * n, s.end());
}

}  // namespace millsim
