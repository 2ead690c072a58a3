#include "engine/dem/neighbor_list.h"

#include <omp.h>
#include <algorithm>
#include <cmath>

namespace millsim {

NeighborList::NeighborList(const std::vector<double>& radius, double skin, const Eigen::Vector3d& lo, const Eigen::Vector3d& hi)
    : radius_(radius), skin_(skin), lo_(lo) {
  double r_min = radius.empty() ? 0.01 : radius[0], r_max = r_min;
  for (double r : radius) {
    r_min = std::min(r_min, r);
    r_max = std::max(r_max, r);
  }
  // Cells as large as the largest pair cut-off while sizes differ by less than 2x (27 cells scanned);
  // for wider mixtures (coal and balls) cells of the smallest cut-off, and large particles scan further.
  cell_ = r_max <= 2 * r_min ? 2 * r_max + skin : 2 * r_min + skin;
  range_.resize(radius.size());
  for (size_t i = 0; i < radius.size(); ++i) range_[i] = std::int16_t(std::max(1.0, std::ceil((2 * radius[i] + skin) / cell_ - 1e-12)));
  auto cells = [&](double a, double b) { return std::max(1, int(std::ceil((b - a) / cell_))); };
  nx_ = cells(lo.x(), hi.x());
  ny_ = cells(lo.y(), hi.y());
  nz_ = cells(lo.z(), hi.z());
  cell_start_.assign(size_t(nx_) * ny_ * nz_ + 1, 0);
  // Row order while a layer of cells is small enough to stay in cache with the layers beside it (the paper
  // slice: 4 x 34 cells, which the Morton curve ran slower), the Morton curve beyond (64 000 balls in a 5.4 m
  // drum, 77 x 34 cells a layer, which it ran faster; the timings: docs/dem.md, "particle order").
  if (size_t(nx_) * ny_ > kRowOrderLayerCells) {
    cell_rank_ = morton_cell_ranks(nx_, ny_, nz_);
  } else {
    cell_rank_.resize(size_t(nx_) * ny_ * nz_);
    for (size_t c = 0; c < cell_rank_.size(); ++c) cell_rank_[c] = std::int32_t(c);
  }
  row_start_.assign(radius.size() + 1, 0);
  incident_start_.assign(radius.size() + 1, 0);
}

namespace {

// The bits of v (< 2^21) spread to every third bit.
std::uint64_t spread3(std::uint64_t v) {
  v &= 0x1fffff;
  v = (v | v << 32) & 0x1f00000000ffffULL;
  v = (v | v << 16) & 0x1f0000ff0000ffULL;
  v = (v | v << 8) & 0x100f00f00f00f00fULL;
  v = (v | v << 4) & 0x10c30c30c30c30c3ULL;
  v = (v | v << 2) & 0x1249249249249249ULL;
  return v;
}

}  // namespace

std::vector<std::int32_t> morton_cell_ranks(int nx, int ny, int nz) {
  const size_t cells = size_t(nx) * ny * nz;
  std::vector<std::pair<std::uint64_t, std::int32_t>> key(cells);
  for (int z = 0; z < nz; ++z)
    for (int y = 0; y < ny; ++y)
      for (int x = 0; x < nx; ++x) {
        const std::int32_t c = std::int32_t((size_t(z) * ny + y) * nx + x);
        key[size_t(c)] = {spread3(std::uint64_t(x)) | spread3(std::uint64_t(y)) << 1 | spread3(std::uint64_t(z)) << 2, c};
      }
  std::sort(key.begin(), key.end());
  std::vector<std::int32_t> rank(cells);
  for (size_t r = 0; r < cells; ++r) rank[size_t(key[r].second)] = std::int32_t(r);
  return rank;
}

int NeighborList::cell_of(const Eigen::Vector3d& x) const {
  // Clamped to the grid; a non-finite coordinate goes to cell 0 (the run's health check reports it).
  auto idx = [&](double v, double lo, int n) {
    const double u = (v - lo) / cell_;
    if (!(u >= 0)) return 0;
    return u >= n - 1 ? n - 1 : int(u);
  };
  return (idx(x.z(), lo_.z(), nz_) * ny_ + idx(x.y(), lo_.y(), ny_)) * nx_ + idx(x.x(), lo_.x(), nx_);
}

void NeighborList::scan(int i, const std::vector<Eigen::Vector3d>& x, const std::int32_t* key, std::vector<std::int32_t>& out) const {
  const int c = particle_cell_[i];
  const int cx = c % nx_, cy = (c / nx_) % ny_, cz = c / (nx_ * ny_);
  const int R = range_[i];
  const double ri = radius_[i];
  const std::int32_t ki = key[i];
  const Eigen::Vector3d xi = x[i];
  // Every candidate is written, and counted where it is a partner: whether a neighbour lies within the cut
  // is a coin toss near the cut, and as a branch the CPU guessed it wrong so often that the guesses were a
  // large part of the scan's time (perf). Without the branch the list builds run faster (docs/benchmark.md,
  // "The DEM: contact kernel and branches"). (Skipping the cells beyond a particle's reach as well, where it scans
  // +-2 cells or more, spared nothing measurable: the candidates are cheap now.)
  static thread_local std::vector<std::int32_t> found;
  std::size_t n = 0;
  for (int z = std::max(0, cz - R); z <= std::min(nz_ - 1, cz + R); ++z)
    for (int y = std::max(0, cy - R); y <= std::min(ny_ - 1, cy + R); ++y) {
      const int row = (z * ny_ + y) * nx_;
      const int c0 = cell_start_[row + std::max(0, cx - R)], c1 = cell_start_[row + std::min(nx_ - 1, cx + R) + 1];
      if (found.size() < n + std::size_t(c1 - c0)) found.resize(std::max(2 * found.size(), n + std::size_t(c1 - c0)));
      std::int32_t* f = found.data();
      for (int m = c0; m < c1; ++m) {
        const int j = cell_particle_[m];
        const double rj = radius_[j];
        // i owns the pair: j is smaller, or as large with a larger key.
        const bool owns = (rj < ri) | ((rj == ri) & (key[j] > ki));
        const double cut = ri + rj + skin_;
        const bool near = (x[j] - xi).squaredNorm() < cut * cut;
        f[n] = j;
        n += std::size_t(owns & near);
      }
    }
  out.insert(out.end(), found.begin(), found.begin() + std::ptrdiff_t(n));
}

void NeighborList::renumber(const std::vector<std::int32_t>& order) {
  std::vector<double> r(order.size());
  std::vector<std::int16_t> range(order.size());
  for (size_t i = 0; i < order.size(); ++i) {
    r[i] = radius_[size_t(order[i])];
    range[i] = range_[size_t(order[i])];
  }
  radius_.swap(r);
  range_.swap(range);
}

std::vector<std::int32_t> NeighborList::cell_order(const std::vector<Eigen::Vector3d>& x) const {
  const int n = int(x.size());
  std::vector<std::int32_t> cell(n), start(cell_start_.size(), 0), order(n);
  for (int i = 0; i < n; ++i) ++start[(cell[i] = cell_rank_[size_t(cell_of(x[i]))]) + 1];
  for (size_t c = 1; c < start.size(); ++c) start[c] += start[c - 1];
  for (int i = 0; i < n; ++i) order[start[cell[i]]++] = i;
  return order;
}

void NeighborList::build(const std::vector<Eigen::Vector3d>& x, int threads) {
  if (identity_.size() != x.size()) {
    identity_.resize(x.size());
    for (size_t i = 0; i < x.size(); ++i) identity_[i] = std::int32_t(i);
  }
  build(x, identity_, nullptr, threads);
}

void NeighborList::build(const std::vector<Eigen::Vector3d>& x, const std::vector<std::int32_t>& key, const std::vector<std::int32_t>* prev_row,
                         int threads) {
  const int n = int(x.size());
  // Cells: a counting sort of the particles by cell (ascending index within a cell).
  particle_cell_.resize(n);
  cell_particle_.resize(n);
  std::fill(cell_start_.begin(), cell_start_.end(), 0);
#pragma omp parallel for num_threads(threads) schedule(static) if (threads > 1)
  for (int i = 0; i < n; ++i) particle_cell_[i] = cell_of(x[i]);
  for (int i = 0; i < n; ++i) ++cell_start_[particle_cell_[i] + 1];
  for (size_t c = 1; c < cell_start_.size(); ++c) cell_start_[c] += cell_start_[c - 1];
  {
    std::vector<std::int32_t> fill(cell_start_.begin(), cell_start_.end() - 1);
    for (int i = 0; i < n; ++i) cell_particle_[fill[particle_cell_[i]]++] = i;
  }

  // Rows in one pass: each thread collects its rows (sorted by key) in its own buffer; after a prefix
  // sum the same static schedule copies them into place, so the list does not depend on the thread count.
  std::swap(row_start_, old_row_start_);
  std::swap(partner_key_, old_partner_key_);
  const std::int32_t* k = key.data();
  build_rows(n, threads, scratch_, row_start_, partner_, [&](int i, std::vector<std::int32_t>& buf) {
    const std::int32_t begin = std::int32_t(buf.size());
    scan(i, x, k, buf);
    std::sort(buf.begin() + begin, buf.end(), [k](std::int32_t a, std::int32_t b) { return k[a] < k[b]; });
  });
  partner_key_.resize(partner_.size());
#pragma omp parallel for num_threads(threads) schedule(static) if (threads > 1)
  for (std::int32_t e = 0; e < std::int32_t(partner_.size()); ++e) partner_key_[e] = k[partner_[e]];
  fill_row_owners(row_start_, owner_, threads);
  // Entry map to the previous build.
  map_previous_entries(old_row_start_, old_partner_key_, row_start_, partner_key_, prev_row, threads, previous_);

  // Incidence rows: the entries in which each particle is the partner, in ascending entry order.
  incident_start_.assign(n + 1, 0);
  for (std::int32_t j : partner_) ++incident_start_[j + 1];
  for (int j = 0; j < n; ++j) incident_start_[j + 1] += incident_start_[j];
  incident_entry_.resize(partner_.size());
  incident_position_.resize(partner_.size());
  {
    std::vector<std::int32_t> fill(incident_start_.begin(), incident_start_.end() - 1);
    for (std::int32_t k = 0; k < std::int32_t(partner_.size()); ++k) {
      const std::int32_t m = fill[partner_[k]]++;
      incident_entry_[m] = k;
      incident_position_[k] = m;
    }
  }
  ++builds_;
}

}  // namespace millsim
