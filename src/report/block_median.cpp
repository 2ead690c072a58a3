#include "report/block_median.h"

#include <cmath>
#include <fstream>

#include "io/input_file.h"
#include "scene/shell_angle.h"
#include "util/stats.h"

namespace millsim {

BlockMedian theta_b_block_median(const std::vector<FlightRow>& rows, double t_from_s, double t_to_s, int blocks) {
  BlockMedian out;
  if (blocks < 2 || !(t_to_s > t_from_s)) return out;
  std::vector<std::vector<double>> by_block(static_cast<size_t>(blocks));
  const double width = (t_to_s - t_from_s) / blocks;
  for (const FlightRow& r : rows) {
    const Flight& f = r.flight;
    if (!r.in_window || !f.lands_below_axis || !(f.t_detach_s >= t_from_s) || !(f.t_detach_s < t_to_s)) continue;
    const int k = std::min(blocks - 1, int((f.t_detach_s - t_from_s) / width));
    by_block[size_t(k)].push_back(shell_theta_unwrapped_deg(f.theta_B_deg));
  }
  out.ok = true;
  for (auto& v : by_block) {
    out.counts.push_back(int(v.size()));
    out.ok = out.ok && int(v.size()) >= kMinPerBlock;
    out.medians.push_back(v.empty() ? NAN : median(v));
  }
  if (!out.ok) return out;
  for (double m : out.medians) out.mean += m / blocks;
  out.se = block_mean_se(out.medians);
  return out;
}

BlockMedian theta_b_block_median(const std::string& flights_csv, double t_from_s, double t_to_s, int blocks) {
  if (!is_input_file(flights_csv)) return {};
  return theta_b_block_median(read_flights_csv(flights_csv), t_from_s, t_to_s, blocks);
}

}  // namespace millsim
