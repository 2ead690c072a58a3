// ShellLoad: the radial load of the charge on the shell over one sample interval, gathered on a grid of shell
// angle and axial position and projected on the shell's modes (observe/shell_modes.h).
//
// A contact's radial impulse on the shell (outward, N s) is spread linearly onto the two nearest angle bins
// (1024 round the shell) and the two nearest axial bins (cloud in cell), so a mode's projection is its shape
// interpolated between bin centres: the error is at most (n dphi)^2 / 8, 0.2 % for n = 34 (the 2 kHz ceiling
// of the paper's mill). The modal force of mode (m, n) over the interval is
//   F_mn = sum over axial bins b of A_b(m) sum over angle bins j of J_bj {cos, sin}(n phi_j) / dt,
// where the axial factors A_b(m) say where along the mill the load acts:
// - `slice` load: the simulated slice sits at `slice_centre_m` from a head, its contacts at their own axial
//   positions (bins of at most 3 cm across the slice): A_b(m) = sin(m pi x_b / L);
// - `uniform` load: the slice's load stands for every slice of an axially uniform charge, acting in phase
//   along the whole length (an upper bound on the coherent excitation): one bin,
//   A(m) = (1 / s) * integral_0^L sin(m pi x / L) dx = L (1 - cos m pi) / (m pi s), s the slice length.
#pragma once

#include <vector>

#include "observe/shell_modes.h"
#include "scene/scene_enums.h"

namespace millsim {

class ShellLoad {
 public:
  /// `slice_length_m`: the simulated slice; `slice_centre_m`: its centre's distance from a head (Slice model).
  ShellLoad(const ShellModes& modes, VibrationLoad model, double slice_length_m, double slice_centre_m);

  /// Adds a radial impulse (outward on the shell, N s) at slice position x (m, from the slice's centre) and shell
  /// angle phi (rad, any value: taken modulo 2 pi).
  void add(double x_m, double phi_rad, double radial_impulse_Ns);
  /// The modal forces of everything added since the last call, as a force held over `dt_s`, into `force_N`
  /// (one per mode); clears the grid.
  void project(double dt_s, std::vector<double>& force_N);

  int angle_bins() const { return kAngleBins; }
  int axial_bins() const { return static_cast<int>(axial_.size()); }
  /// The grid's contents (for a checkpoint taken between samples), and back.
  const std::vector<double>& grid() const { return grid_; }
  void set_grid(const std::vector<double>& g);

 private:
  static constexpr int kAngleBins = 1024;
  const ShellModes& modes_;
  double slice_length_m_;
  std::vector<std::vector<double>> axial_;  // per axial bin: A_b(m), m = 0 .. max_m
  double x0_m_ = 0, dx_m_ = 0;               // first axial bin centre (slice coordinates) and bin spacing
  std::vector<double> grid_;                 // impulses [axial bin][angle bin]. N s
  std::vector<double> cos_, sin_;            // [angle bin][n], n = 0 .. max_n
  std::vector<double> c_, s_;                // scratch: [axial bin][n]
};

}  // namespace millsim
