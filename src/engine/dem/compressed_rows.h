// CompressedRows: the row-building steps the DEM's two Verlet lists share (pairs in NeighborList, walls
// in WallList). Rows of int32 entries, one per particle, built in parallel into per-thread buffers and
// copied into place with the same static schedule, so the result does not depend on the thread count;
// and the map of each entry to the same entry of the previous build, which carries contact history over.
#pragma once

#include <omp.h>

#include <algorithm>
#include <cstdint>
#include <vector>

namespace millsim {

/// Scratch space of build_rows, kept between builds to avoid reallocation.
struct RowScratch {
  std::vector<std::int32_t> row_local;            // start of each row in its thread's buffer
  std::vector<std::vector<std::int32_t>> buffer;  // per-thread rows of a build
};

/// Builds rows for n particles: fill(i, buf) appends particle i's entries (in ascending order) to buf.
/// On return entries[row_start[i] .. row_start[i + 1]) is row i.
template <class Fill>
void build_rows(int n, int threads, RowScratch& scratch, std::vector<std::int32_t>& row_start, std::vector<std::int32_t>& entries, Fill&& fill) {
  row_start.assign(n + 1, 0);
  scratch.row_local.resize(n);
  if (int(scratch.buffer.size()) < threads) scratch.buffer.resize(threads);
#pragma omp parallel num_threads(threads) if (threads > 1)
  {
    std::vector<std::int32_t>& buf = scratch.buffer[omp_get_thread_num()];
    buf.clear();
#pragma omp for schedule(static, 64)
    for (int i = 0; i < n; ++i) {
      const std::int32_t begin = std::int32_t(buf.size());
      fill(i, buf);
      scratch.row_local[i] = begin;
      row_start[i + 1] = std::int32_t(buf.size()) - begin;
    }
#pragma omp single
    {
      for (int i = 0; i < n; ++i) row_start[i + 1] += row_start[i];
      entries.resize(row_start[n]);
    }
#pragma omp for schedule(static, 64)
    for (int i = 0; i < n; ++i)
      std::copy(buf.begin() + scratch.row_local[i], buf.begin() + scratch.row_local[i] + (row_start[i + 1] - row_start[i]),
                entries.begin() + row_start[i]);
  }
}

/// The row of each entry: owner[e] = i for the entries e of row i (row_start as build_rows leaves it).
inline void fill_row_owners(const std::vector<std::int32_t>& row_start, std::vector<std::int32_t>& owner, int threads) {
  const int n = int(row_start.size()) - 1;
  owner.resize(n > 0 ? size_t(row_start[size_t(n)]) : 0);
#pragma omp parallel for num_threads(threads) schedule(static) if (threads > 1)
  for (int i = 0; i < n; ++i)
    for (std::int32_t e = row_start[size_t(i)]; e < row_start[size_t(i) + 1]; ++e) owner[size_t(e)] = i;
}

/// For each entry of the new rows, the index of the same entry in the old rows, or -1: a merge of the old
/// and the new row of each particle by key (old_keys, keys: one per entry, ascending within a row).
/// prev_row[i] is the old row of the particle whose new row is i (the particles were renumbered between
/// the builds); nullptr: the same row. All -1 when the particle count changed.
inline void map_previous_entries(const std::vector<std::int32_t>& old_start, const std::vector<std::int32_t>& old_keys,
                                 const std::vector<std::int32_t>& start, const std::vector<std::int32_t>& keys,
                                 const std::vector<std::int32_t>* prev_row, int threads, std::vector<std::int32_t>& previous) {
  previous.assign(keys.size(), -1);
  if (old_start.size() != start.size()) return;
  const int n = int(start.size()) - 1;
#pragma omp parallel for num_threads(threads) schedule(static, 64) if (threads > 1)
  for (int i = 0; i < n; ++i) {
    const int p = prev_row ? (*prev_row)[i] : i;
    std::int32_t a = old_start[p];
    const std::int32_t a_end = old_start[p + 1];
    for (std::int32_t k = start[i]; k < start[i + 1]; ++k) {
      while (a < a_end && old_keys[a] < keys[k]) ++a;
      if (a < a_end && old_keys[a] == keys[k]) previous[k] = a;
    }
  }
}

}  // namespace millsim
