// FrameTotals (engine/frame.h): the sums over a frame's particles that observers read every step, in fixed
// blocks. An engine that has the frame's particles on several threads sums its blocks there
// (frame.totals_valid); observers of other engines sum them here. The block order fixes the bits either way.
#pragma once

#include <cstddef>

#include "engine/frame.h"

namespace millsim {

/// Particles per block (charge order).
inline constexpr std::size_t kFrameTotalsBlock = 256;

/// The totals of particles [begin, end) of f, with gravity g (m/s^2).
FrameTotals block_totals(const Frame& f, std::size_t begin, std::size_t end, double gravity_m_s2);
/// Adds the totals of the next block (in charge order) to `total`.
void add_block(FrameTotals& total, const FrameTotals& block);
/// The totals of the whole frame: its blocks in order (f.totals where the engine summed them for g).
FrameTotals frame_totals(const Frame& f, double gravity_m_s2);

}  // namespace millsim
