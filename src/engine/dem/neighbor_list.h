// NeighborList: the Verlet list of the DEM engine. Pairs closer than r_i + r_j + skin are found through a
// cell grid and listed once each, in compressed rows (one row per owner particle), so that a force pass
// can compute every pair once and still sum each particle's forces in a fixed order (see DemEngine).
// The list stays valid until some particle has moved more than skin / 2 since the build.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "engine/dem/compressed_rows.h"

namespace millsim {

/// The place of each cell of an nx x ny x nz grid (cells numbered (z ny + y) nx + x) along a Morton
/// (Z-order) curve. Particles sorted by it sit close in memory to their neighbours in all three directions;
/// in row order a neighbour one layer up sat a whole layer of cells away, which in a long drum (64 000 balls,
/// 77 x 34 cells a layer) put each partner pass's pair results a megabyte apart.
std::vector<std::int32_t> morton_cell_ranks(int nx, int ny, int nz);

class NeighborList {
 public:
  /// A list for particles of the given radii (m) that stay inside the box [lo, hi] (m; particles outside
  /// are put into the boundary cells), with a skin (m) > 0.
  NeighborList(const std::vector<double>& radius_m, double skin_m, const Eigen::Vector3d& lo_m, const Eigen::Vector3d& hi_m);

  /// Rebuilds the list for the centres x (m) with up to `threads` OpenMP threads. The row of particle i
  /// holds its partners j with r_j < r_i, or r_j == r_i and key[j] > key[i] (the larger particle owns a
  /// pair, so a small particle searches only the cells within 2 r_i + skin), sorted by key. Keys are
  /// distinct per particle and follow a particle when the particles are renumbered (the DEM engine gives
  /// each particle's charge index), so a pair keeps its owner and its row order whatever the numbering.
  /// prev_row[i]: the index particle i had at the previous build (nullptr: the same), for previous_entry().
  /// The result does not depend on the thread count.
  void build(const std::vector<Eigen::Vector3d>& x, const std::vector<std::int32_t>& key, const std::vector<std::int32_t>* prev_row, int threads);
  /// The same with key[i] = i and no renumbering.
  void build(const std::vector<Eigen::Vector3d>& x, int threads);
  /// The particles were renumbered: new particle i is old particle order[i].
  void renumber(const std::vector<std::int32_t>& order);
  /// The particles in cell order (ascending index within a cell): a renumbering that puts neighbours in
  /// space next to each other in memory. Cells in row order (z, then y, then x) while a layer of cells
  /// (nx x ny) has at most kRowOrderLayerCells, along a Morton curve (morton_cell_ranks) beyond.
  std::vector<std::int32_t> cell_order(const std::vector<Eigen::Vector3d>& x) const;
  /// Most cells in a layer (nx x ny) for which cell_order keeps row order.
  static constexpr std::size_t kRowOrderLayerCells = 1024;

  /// Number of listed pairs.
  std::size_t size() const { return partner_.size(); }
  /// Entries [row_begin(i), row_end(i)) are the pairs owned by particle i.
  std::int32_t row_begin(int i) const { return row_start_[i]; }
  std::int32_t row_end(int i) const { return row_start_[i + 1]; }
  /// Partner particle of entry k.
  std::int32_t partner(std::int32_t k) const { return partner_[k]; }
  const std::int32_t* partners() const { return partner_.data(); }
  /// Owner particle of each entry (the row it is in).
  const std::int32_t* owners() const { return owner_.data(); }
  /// Entries in which particle j is the partner: incident(m) for m in [incident_begin(j), incident_end(j)), ascending.
  std::int32_t incident_begin(int j) const { return incident_start_[j]; }
  std::int32_t incident_end(int j) const { return incident_start_[j + 1]; }
  std::int32_t incident(std::int32_t m) const { return incident_entry_[m]; }
  /// The place m of entry k in its partner's incidence row (incident(incident_position(k)) == k).
  std::int32_t incident_position(std::int32_t k) const { return incident_position_[k]; }
  /// For each entry of the last build, the entry of the same pair in the build before (-1 if it is new).
  const std::vector<std::int32_t>& previous_entry() const { return previous_; }
  /// Skin. m
  double skin_m() const { return skin_; }
  /// Builds so far.
  long builds() const { return builds_; }
  /// Edge of a grid cell. m
  double cell_m() const { return cell_; }

 private:
  int cell_of(const Eigen::Vector3d& x) const;
  /// Appends the partners of particle i (those it owns within the cut, in cell order) to out.
  void scan(int i, const std::vector<Eigen::Vector3d>& x, const std::int32_t* key, std::vector<std::int32_t>& out) const;

  std::vector<double> radius_;
  std::vector<std::int16_t> range_;  // cells searched in each direction per particle
  double skin_ = 0, cell_ = 0;
  Eigen::Vector3d lo_;
  int nx_ = 1, ny_ = 1, nz_ = 1;
  std::vector<std::int32_t> cell_start_, cell_particle_, particle_cell_;
  std::vector<std::int32_t> owner_;  // each entry's row
  std::vector<std::int32_t> cell_rank_;  // place of each cell (numbered (z ny + y) nx + x) in the renumbering
  std::vector<std::int32_t> row_start_, partner_, partner_key_;  // rows; partner and its key per entry
  std::vector<std::int32_t> old_row_start_, old_partner_key_;
  std::vector<std::int32_t> identity_;
  std::vector<std::int32_t> incident_start_, incident_entry_, incident_position_;
  std::vector<std::int32_t> previous_;
  RowScratch scratch_;
  long builds_ = 0;
};

}  // namespace millsim
