#include "charge/settled_bed.h"

#include <cmath>
#include <sstream>
#include <toml++/toml.h>

#include "io/frame_file.h"
#include "scene/toml_guard.h"
#include "util/error.h"

namespace millsim {
namespace {

/// The [mill] table of a resolved scene as text ("" when it has none or does not parse).
std::string mill_table(const std::string& resolved_toml) {
  try {
    check_scene_text(resolved_toml, "settled bed");  // the bed's text comes from a file: bounded before parsing
    const toml::table t = toml::parse(resolved_toml);
    const toml::table* m = t["mill"].as_table();
    if (!m) return "";
    std::ostringstream o;
    o << *m;
    return o.str();
  } catch (const toml::parse_error&) {
    return "";
  } catch (const InputError&) {
    return "";
  }
}

bool same(double a, double b) { return std::abs(a - b) <= 1e-12 * std::max(std::abs(a), std::abs(b)); }

}  // namespace

void apply_settled_bed(const Scene& s, Charge& ch) {
  const std::string where = s.where("run.bed") + ": run.bed: " + s.run.bed;
  const std::string allowed =
      "; allowed: a settled_bed.msf written by a run of this mill, charge and seed (outputs.settled_bed = true), or a frame such a run wrote while "
      "the drum turned (frames/frame_N.msf)";
  StoredFrame bed;
  try {
    bed = read_frame_binary(s.run.bed);
  } catch (const InputError& e) {
    throw InputError(where + ": " + e.what());
  }
  const Frame& f = bed.frame;
  // What the frame says, against its own step (dt_s): the settled bed is the frame that reached t = 0 within
  // half a step (observe/settled_bed_writer.h); before it a frame of settling, after it one of a turning charge.
  if (!(f.dt_s > 0 && std::isfinite(f.dt_s)))
    throw InputError(where + ": its header gives no time step (dt_s) to tell a settled bed from a turning charge" + allowed);
  const double half_step = 0.5 * f.dt_s * (1 + 1e-9);
  if (!std::isfinite(f.time_s) || f.time_s < -half_step)
    throw InputError(where + ": its frame is at t = " + std::to_string(f.time_s) + " s, during settling (t < 0)" + allowed);
  const bool turning = f.time_s > half_step;
  if (turning && !(f.time_s < s.run.duration_s))
    throw InputError(where + ": its frame is at t = " + std::to_string(f.time_s) + " s, not before this run's end (run.duration_s = " +
                     std::to_string(s.run.duration_s) + " s)" + allowed + ", with run.duration_s after its time");
  if (turning && !(std::abs(f.drum_speed_rad_s - s.drum_speed_at(f.time_s)) <= 1e-3 * s.mill.speed_rad_s))
    throw InputError(where + ": its drum turns at " + std::to_string(f.drum_speed_rad_s) + " rad/s at t = " + std::to_string(f.time_s) +
                     " s, this scene's at " + std::to_string(s.drum_speed_at(f.time_s)) + " rad/s (another run.spinup_s?)" + allowed);
  if (turning && !std::isfinite(f.drum_angle_rad)) throw InputError(where + ": its drum angle is not finite" + allowed);
  if (mill_table(bed.scene_toml) != mill_table(s.resolved_toml)) throw InputError(where + ": settled in another mill (its [mill] differs from this scene's)" + allowed);
  if (f.size() != ch.particles.size())
    throw InputError(where + ": " + std::to_string(f.size()) + " particles where this scene's charge has " + std::to_string(ch.particles.size()) + allowed);
  const double half_x = 0.5 * s.run.slice_length_m, r_shell = s.mill.radius_m;
  for (size_t i = 0; i < ch.particles.size(); ++i) {
    Particle& p = ch.particles[i];
    if (!same(f.props->radius_m[i], p.radius_m) || !same(f.props->mass_kg[i], p.mass_kg) || f.props->species[i] != p.species)
      throw InputError(where + ": particle " + std::to_string(i) + " differs in radius, mass or species from this scene's charge (another charge or seed?)" + allowed);
    const Eigen::Vector3d& x = f.position_m[i];
    if (std::abs(x.x()) > half_x || std::hypot(x.y(), x.z()) > r_shell)
      throw InputError(where + ": particle " + std::to_string(i) + " lies outside this scene's slice" + allowed);
    p.position_m = x;
    p.velocity_m_s = f.velocity_m_s[i];
    p.omega_rad_s = f.omega_rad_s[i];
  }
  ch.turning.reset();
  if (turning) ch.turning = TurningStart{f.time_s, f.drum_angle_rad};
}

}  // namespace millsim
