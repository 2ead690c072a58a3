#include "observe/shell_load.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace millsim {

namespace {
constexpr double kTwoPi = 2 * std::numbers::pi;
}

ShellLoad::ShellLoad(const ShellModes& modes, VibrationLoad model, double slice_length_m, double slice_centre_m)
    : modes_(modes), slice_length_m_(slice_length_m) {
  const int mm = modes.max_m(), nn = modes.max_n();
  const double L = modes.structure().length_m;
  if (model == VibrationLoad::Uniform) {
    std::vector<double> a(mm + 1, 0.0);
    for (int m = 1; m <= mm; ++m) a[m] = L * (1 - std::cos(m * std::numbers::pi)) / (m * std::numbers::pi * slice_length_m);
    axial_.push_back(a);
  } else {
    const int nb = std::max(2, static_cast<int>(std::ceil(slice_length_m / 0.03)) + 1);
    dx_m_ = slice_length_m / (nb - 1);
    x0_m_ = -0.5 * slice_length_m;
    for (int b = 0; b < nb; ++b) {
      std::vector<double> a;
      modes.axial_factors(slice_centre_m + x0_m_ + b * dx_m_, a);
      axial_.push_back(a);
    }
  }
  grid_.assign(axial_.size() * kAngleBins, 0.0);
  cos_.resize(size_t(kAngleBins) * (nn + 1)), sin_.resize(size_t(kAngleBins) * (nn + 1));
  for (int j = 0; j < kAngleBins; ++j)
    for (int n = 0; n <= nn; ++n) {
      cos_[size_t(j) * (nn + 1) + n] = std::cos(n * kTwoPi * j / kAngleBins);
      sin_[size_t(j) * (nn + 1) + n] = std::sin(n * kTwoPi * j / kAngleBins);
    }
}

void ShellLoad::add(double x_m, double phi_rad, double J) {
  double u = phi_rad / kTwoPi;
  u = (u - std::floor(u)) * kAngleBins;
  const int j0 = std::min(kAngleBins - 1, static_cast<int>(u));
  const double wj = u - j0;
  const int j1 = (j0 + 1) % kAngleBins;
  int b0 = 0, b1 = 0;
  double wb = 0;
  if (axial_.size() > 1) {
    const double v = std::clamp((x_m - x0_m_) / dx_m_, 0.0, double(axial_.size() - 1));
    b0 = std::min(static_cast<int>(axial_.size()) - 2, static_cast<int>(v));
    wb = v - b0;
    b1 = b0 + 1;
  }
  double* g0 = &grid_[size_t(b0) * kAngleBins];
  double* g1 = &grid_[size_t(b1) * kAngleBins];
  g0[j0] += J * (1 - wj) * (1 - wb), g0[j1] += J * wj * (1 - wb);
  g1[j0] += J * (1 - wj) * wb, g1[j1] += J * wj * wb;
}

void ShellLoad::project(double dt_s, std::vector<double>& force_N) {
  const int nn = modes_.max_n(), nb = axial_bins();
  c_.assign(size_t(nb) * (nn + 1), 0.0), s_.assign(size_t(nb) * (nn + 1), 0.0);
  for (int b = 0; b < nb; ++b) {
    double* g = &grid_[size_t(b) * kAngleBins];
    double* cb = &c_[size_t(b) * (nn + 1)];
    double* sb = &s_[size_t(b) * (nn + 1)];
    for (int j = 0; j < kAngleBins; ++j) {
      if (g[j] == 0) continue;
      const double J = g[j];
      const double* ct = &cos_[size_t(j) * (nn + 1)];
      const double* st = &sin_[size_t(j) * (nn + 1)];
      for (int n = 0; n <= nn; ++n) cb[n] += J * ct[n], sb[n] += J * st[n];
      g[j] = 0;
    }
  }
  const auto& ms = modes_.modes();
  force_N.assign(ms.size(), 0.0);
  for (size_t i = 0; i < ms.size(); ++i) {
    const auto& md = ms[i];
    const std::vector<double>& src = md.sine ? s_ : c_;
    double f = 0;
    for (int b = 0; b < nb; ++b) f += axial_[b][md.m] * src[size_t(b) * (nn + 1) + md.n];
    force_N[i] = f / dt_s;
  }
}

void ShellLoad::set_grid(const std::vector<double>& g) {
  if (g.size() == grid_.size()) grid_ = g;
}

}  // namespace millsim
