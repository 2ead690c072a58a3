#include "observe/measurement_catalogue.h"

#include <sstream>
#include <unordered_map>

namespace millsim {
namespace {

using K = MeasureKind;

}  // namespace

const std::vector<MeasureSpec>& measurement_catalogue() {
  static const std::vector<MeasureSpec> c = {
      // Run facts (the runner).
      {"summary_format", K::Count, "count", "layout version of summary.json (2: values at the top level, units and errors under \"measurements\")"},
      {"scene", K::Text, "", "the scene's name"},
      {"engine", K::Text, "", "engine that ran: bullet or dem"},
      {"precision", K::Text, "", "floating-point precision of the engine (single or double)"},
      {"threads", K::Count, "count", "threads the engine used"},
      {"balls", K::Count, "count", "balls in the slice"},
      {"coal", K::Count, "count", "coal particles in the slice"},
      {"particles", K::Count, "count", "all particles in the slice"},
      {"ball_d50_m", K::Number, "m", "mass-median diameter of the slice's balls (half their mass in smaller balls; psd.csv has the classes)"},
      {"coal_d50_m", K::Number, "m", "mass-median diameter of the slice's coal (with coal only)"},
      {"slice_length_m", K::Number, "m", "axial length of the simulated slice"},
      {"dt_s", K::Number, "s", "time step"},
      {"dt_rule", K::Text, "", "how the time step was chosen"},
      {"steps", K::Count, "count", "steps taken (settling and rotation)"},
      {"simulated_s", K::Number, "s", "simulated time (settling and rotation)"},
      {"rotation_s", K::Number, "s", "simulated time since the drum started to turn"},
      {"wall_s", K::Number, "s", "wall-clock time of the stepping loop (summed over the segments of a resumed run)"},
      {"wall_s_per_simulated_s", K::Number, "1", "wall seconds per simulated second"},
      {"particle_steps_per_s", K::Number, "1/s", "particles times steps per wall second"},
      {"bond_power_kW", K::Number, "kW", "Bond's empirical power of the full mill (Rowland & Kjos form); null at or above critical speed, where the formula does not hold"},
      {"fraction_of_critical_speed", K::Number, "1", "drum speed as a fraction of the critical speed"},
      {"seed", K::Count, "count", "random seed of the charge builder"},
      {"partial", K::Flag, "", "the run ended early (interrupted or stopped by a health check)"},
      {"interrupted", K::Flag, "", "the run was interrupted by SIGINT or SIGTERM"},
      {"signal", K::Text, "", "the signal that interrupted the run (SIGINT or SIGTERM)"},
      {"stopped_at_s", K::Number, "s", "simulated time at which the run stopped as asked (millsim run --stop-at)"},
      {"resumed", K::Count, "count", "times the run was resumed from a checkpoint (millsim run --resume)"},
      {"failed", K::Flag, "", "a health check stopped the run"},
      {"failure", K::Text, "", "the health check's message"},
      {"state_hash", K::Text, "", "FNV-1a hash of the last frame's positions and velocities (determinism check)"},
      // HealthMonitor.
      {"health", K::Counts, "count", "frames that failed each health check"},
      {"escaped", K::Count, "count", "particles that left the mill"},
      {"max_overlap_rel", K::Number, "1", "largest contact overlap seen, as a fraction of the smaller radius"},
      // OverlapMeter: contact depths over the statistics window, per pair type (every touching contact at every step).
      {"overlap_ball_ball_contact_steps", K::Count, "count", "ball-ball contacts summed over the steps of the statistics window"},
      {"overlap_ball_ball_median_rel", K::Number, "1", "median overlap of ball-ball contacts / the smaller radius (binned: within 6 %)"},
      {"overlap_ball_ball_p99_rel", K::Number, "1", "99th-percentile overlap of ball-ball contacts / the smaller radius (binned: within 6 %)"},
      {"overlap_ball_ball_max_rel", K::Number, "1", "deepest overlap of a ball-ball contact / the smaller radius, statistics window"},
      {"overlap_ball_coal_contact_steps", K::Count, "count", "ball-coal contacts summed over the steps of the statistics window"},
      {"overlap_ball_coal_median_rel", K::Number, "1", "median overlap of ball-coal contacts / the smaller radius (binned: within 6 %)"},
      {"overlap_ball_coal_p99_rel", K::Number, "1", "99th-percentile overlap of ball-coal contacts / the smaller radius (binned: within 6 %)"},
      {"overlap_ball_coal_max_rel", K::Number, "1", "deepest overlap of a ball-coal contact / the smaller radius, statistics window"},
      {"overlap_coal_coal_contact_steps", K::Count, "count", "coal-coal contacts summed over the steps of the statistics window"},
      {"overlap_coal_coal_median_rel", K::Number, "1", "median overlap of coal-coal contacts / the smaller radius (binned: within 6 %)"},
      {"overlap_coal_coal_p99_rel", K::Number, "1", "99th-percentile overlap of coal-coal contacts / the smaller radius (binned: within 6 %)"},
      {"overlap_coal_coal_max_rel", K::Number, "1", "deepest overlap of a coal-coal contact / the smaller radius, statistics window"},
      {"overlap_ball_wall_contact_steps", K::Count, "count", "ball-shell and ball-lifter contacts summed over the steps of the statistics window"},
      {"overlap_ball_wall_median_rel", K::Number, "1", "median overlap of ball-shell and ball-lifter contacts / the smaller radius (binned: within 6 %)"},
      {"overlap_ball_wall_p99_rel", K::Number, "1", "99th-percentile overlap of ball-shell and ball-lifter contacts / the smaller radius (binned: within 6 %)"},
      {"overlap_ball_wall_max_rel", K::Number, "1", "deepest overlap of a ball-shell and ball-lifter contact / the smaller radius, statistics window"},
      {"overlap_coal_wall_contact_steps", K::Count, "count", "coal-shell and coal-lifter contacts summed over the steps of the statistics window"},
      {"overlap_coal_wall_median_rel", K::Number, "1", "median overlap of coal-shell and coal-lifter contacts / the smaller radius (binned: within 6 %)"},
      {"overlap_coal_wall_p99_rel", K::Number, "1", "99th-percentile overlap of coal-shell and coal-lifter contacts / the smaller radius (binned: within 6 %)"},
      {"overlap_coal_wall_max_rel", K::Number, "1", "deepest overlap of a coal-shell and coal-lifter contact / the smaller radius, statistics window"},
      {"overlap_ball_end_contact_steps", K::Count, "count", "ball-end wall contacts summed over the steps of the statistics window"},
      {"overlap_ball_end_median_rel", K::Number, "1", "median overlap of ball-end wall contacts / the smaller radius (binned: within 6 %)"},
      {"overlap_ball_end_p99_rel", K::Number, "1", "99th-percentile overlap of ball-end wall contacts / the smaller radius (binned: within 6 %)"},
      {"overlap_ball_end_max_rel", K::Number, "1", "deepest overlap of a ball-end wall contact / the smaller radius, statistics window"},
      {"overlap_coal_end_contact_steps", K::Count, "count", "coal-end wall contacts summed over the steps of the statistics window"},
      {"overlap_coal_end_median_rel", K::Number, "1", "median overlap of coal-end wall contacts / the smaller radius (binned: within 6 %)"},
      {"overlap_coal_end_p99_rel", K::Number, "1", "99th-percentile overlap of coal-end wall contacts / the smaller radius (binned: within 6 %)"},
      {"overlap_coal_end_max_rel", K::Number, "1", "deepest overlap of a coal-end wall contact / the smaller radius, statistics window"},
      {"overlap_warning", K::Text, "", "pair types whose 99th-percentile overlap passed run.warn_overlap_p99_rel (\"\" if none)"},
      {"health_first_failure", K::Text, "", "the first health check that failed, with its frame"},
      // PowerMeter (statistics window: from run.startup_s to the end).
      {"statistics_window_s", K::Number, "s", "length of the statistics window"},
      {"revolutions", K::Number, "1", "drum revolutions in the statistics window"},
      {"power_blocks", K::Count, "count", "quarter-revolution blocks the power's standard error rests on"},
      {"power_W_per_m", K::Number, "W/m", "drive power of the slice per metre of mill length (torque x speed / slice length)"},
      {"power_W_per_m_stderr", K::Number, "W/m", "standard error of power_W_per_m from quarter-revolution block means"},
      {"power_kW_full_mill", K::Number, "kW", "power_W_per_m times the mill's length"},
      {"torque_Nm", K::Number, "N m", "mean drive torque on the slice's drum"},
      {"gravity_torque_Nm", K::Number, "N m", "mean torque of gravity on the charge about the axis"},
      {"torque_balance_rel_error", K::Number, "1", "|drive torque - (gravity torque - dL/dt)| / |gravity torque| over the window"},
      {"torque_balance_max_interval_rel_error", K::Number, "1", "the same, worst over the output intervals"},
      {"kinetic_J_mean", K::Number, "J", "mean kinetic energy of the charge"},
      {"com_y_m", K::Number, "m", "mean y of the charge's centre of mass"},
      {"com_z_m", K::Number, "m", "mean z of the charge's centre of mass"},
      // ChargeMotion.
      {"airborne_ball_fraction", K::Number, "1", "mean fraction of balls touching nothing"},
      {"cataracting_ball_fraction", K::Number, "1", "mean fraction of balls touching nothing above the axis"},
      {"highest_cataract_z_m", K::Number, "m", "highest z of an airborne ball"},
      {"mean_ball_speed_m_s", K::Number, "m/s", "mean ball speed"},
      // FrameWriter.
      {"frames_written", K::Count, "count", "frame files written"},
      // Snapshotter (render/).
      {"snapshots_written", K::Count, "count", "charge-motion snapshots (PNG) written"},
      // Tracker (flights that detach in the statistics window).
      {"flights", K::Count, "count", "outermost-ball flights in the window"},
      {"flights_landing", K::Count, "count", "of those, flights whose collision point D lies below the axis"},
      {"flights_midair", K::Count, "count", "flights that ended above the axis (met another ball in the air)"},
      {"flights_total", K::Count, "count", "flights of the whole run, window or not"},
      {"min_flight_s", K::Number, "s", "shortest contact-free spell counted as a flight"},
      {"theta_B_median_deg", K::Number, "deg", "median shell angle of B, the shell point nearest D (landing flights)"},
      {"theta_B_iqr_deg", K::Number, "deg", "inter-quartile range of theta_B"},
      {"detach_theta_median_deg", K::Number, "deg", "median shell angle of the detachment point (all flights)"},
      {"detach_theta_iqr_deg", K::Number, "deg", "inter-quartile range of the detachment angle"},
      {"detach_speed_median_m_s", K::Number, "m/s", "median speed at detachment (all flights)"},
      {"impact_speed_median_m_s", K::Number, "m/s", "median speed at D (landing flights)"},
      {"impact_speed_iqr_m_s", K::Number, "m/s", "inter-quartile range of the speed at D"},
      {"flight_time_median_s", K::Number, "s", "median flight time, detachment to D (landing flights)"},
      {"D_median_m", K::Pair, "m", "median collision point D (landing flights)"},
      {"D_iqr_m", K::Pair, "m", "inter-quartile range of D"},
      {"B_median_m", K::Pair, "m", "median shell point B (landing flights)"},
      {"G_median_m", K::Pair, "m", "median detachment point G (all flights)"},
      {"vG_median_m_s", K::Pair, "m/s", "median velocity at detachment (all flights)"},
      {"ball_C", K::Count, "count", "particle index of the paper's ball C (-1: none)"},
      {"detach_theta_q1_deg", K::Number, "deg", "lower quartile of the detachment angle (all flights)"},
      {"detach_theta_q3_deg", K::Number, "deg", "upper quartile of the detachment angle (all flights)"},
      // LandingClasses: the landing flights by where B lies (observe/landing_classes.h).
      {"theta_B_toe_fraction", K::Number, "1", "fraction of landing flights whose B lies before C, on the toe side (90-360 deg: the paper's B)"},
      {"theta_B_toe_median_deg", K::Number, "deg", "median theta_B of the toe-side landings"},
      {"theta_B_toe_mode_deg", K::Number, "deg", "peak of the toe-side landings' kernel density (2 deg bandwidth)"},
      {"theta_B_past_c_fraction", K::Number, "1", "fraction of landing flights whose B lies within 30 deg past C"},
      {"theta_B_past_c_median_deg", K::Number, "deg", "median theta_B of the landings within 30 deg past C"},
      {"theta_B_past_c_mode_deg", K::Number, "deg", "peak of those landings' kernel density (2 deg bandwidth)"},
      {"theta_B_rising_fraction", K::Number, "1", "fraction of landing flights whose B lies 30-90 deg up the rising side"},
      {"theta_B_rising_median_deg", K::Number, "deg", "median theta_B of the rising-side landings"},
      {"theta_B_rising_mode_deg", K::Number, "deg", "peak of the rising-side landings' kernel density (2 deg bandwidth)"},
      // The outer-ball layer (outputs.tracker_outer_layer: no ball outboard, balls carried on coal included).
      {"outer_flights", K::Count, "count", "outer-ball-layer flights in the window"},
      {"outer_flights_landing", K::Count, "count", "of those, flights whose D lies below the axis"},
      {"outer_theta_B_median_deg", K::Number, "deg", "median theta_B of the outer-ball layer's landing flights"},
      {"outer_theta_B_toe_fraction", K::Number, "1", "fraction of those whose B lies on the toe side (before C)"},
      {"outer_theta_B_toe_median_deg", K::Number, "deg", "median theta_B of the outer-ball layer's toe-side landings"},
      {"outer_detach_theta_median_deg", K::Number, "deg", "median detachment angle of the outer-ball layer's flights"},
      {"outer_detach_theta_q1_deg", K::Number, "deg", "lower quartile of that detachment angle"},
      {"outer_detach_theta_q3_deg", K::Number, "deg", "upper quartile of that detachment angle"},
      // ChargeProfile.
      {"profile_samples", K::Count, "count", "frames the charge profile rests on"},
      {"shoulder_deg", K::Number, "deg", "shoulder: where the charge leaves the shell on the rising side"},
      {"toe_deg", K::Number, "deg", "toe: where the falling charge meets the shell"},
      {"com_angle_deg", K::Number, "deg", "shell angle of the charge's mean centre of mass"},
      {"regime", K::Text, "", "motion regime: cascading, cataracting or centrifuging"},
      {"corotating_ball_fraction", K::Number, "1", "mean fraction of balls moving with the drum"},
      {"profile_band_m", K::Number, "m", "width of the near-shell band the profile is taken in"},
      {"profile_threshold", K::Number, "1", "solid fraction at which a profile bin counts as charge (half the largest; shoulder and toe)"},
      // ShellImpactMap.
      {"shell_impacts", K::Count, "count", "particle impacts on the shell and lifters in the window"},
      {"shell_impact_energy_J", K::Number, "J", "their summed impact energy 1/2 m v_n^2"},
      {"shell_impact_min_approach_m_s", K::Number, "m/s", "smallest normal approach speed counted as an impact"},
      {"shell_impact_smoothing_sigma_deg", K::Number, "deg", "Gaussian smoothing of the impact maps"},
      {"shell_impact_window_s", K::Number, "s",
       "time the impact maps were gathered over (the statistics window); their densities are per second of it"},
      {"theta_peak_shell_deg", K::Number, "deg", "peak of the direct shell impact-energy map"},
      {"theta_peak_width_deg", K::Number, "deg", "full width at half maximum of that peak"},
      {"theta_peak_width_se_deg", K::Number, "deg", "jackknife standard error of that width over the blocks (each left out in turn)"},
      {"theta_peak_shell_se_deg", K::Number, "deg", "standard error of theta_peak_shell_deg from block peaks"},
      {"theta_peak_blocks", K::Count, "count", "blocks the impact peaks' standard errors rest on"},
      {"charge_impacts", K::Count, "count", "tracked flights that loaded the shell at B"},
      {"theta_peak_charge_deg", K::Number, "deg", "peak of the impact-energy map at B (the paper's construction)"},
      {"theta_peak_charge_width_deg", K::Number, "deg", "full width at half maximum of that peak"},
      {"theta_peak_charge_width_se_deg", K::Number, "deg", "jackknife standard error of that width over the blocks (each left out in turn)"},
      {"theta_peak_charge_se_deg", K::Number, "deg", "standard error of theta_peak_charge_deg from block peaks"},
      {"theta_peak_load_deg", K::Number, "deg", "peak of the shell's normal load (impulse) map"},
      // ShellSensor.
      {"shell_sensors", K::Count, "count", "synthetic accelerometers on the shell"},
      {"shell_sensor_reach_m", K::Number, "m", "distance within which a contact shakes a sensor"},
      {"shell_sensor_highpass_hz", K::Number, "Hz", "high-pass corner of the sensor signal"},
      {"shell_sensor_smoothing_sigma_deg", K::Number, "deg", "Gaussian smoothing of the sensors' vibration map"},
      {"theta_peak_sensor_deg", K::Number, "deg", "peak of the sensors' vibration map"},
      {"theta_peak_sensor_width_deg", K::Number, "deg", "full width at half maximum of that peak"},
      {"theta_peak_sensor_width_se_deg", K::Number, "deg", "jackknife standard error of that width over the blocks (each left out in turn)"},
      {"theta_peak_sensor_se_deg", K::Number, "deg", "standard error of theta_peak_sensor_deg from block peaks"},
      // ShellVibration (docs/vibration.md).
      {"vibration_modes", K::Count, "count", "shell modes below the ceiling in the elastic shell model"},
      {"vibration_sample_rate_hz", K::Number, "Hz", "sample rate of the shell model and its accelerometers"},
      {"vibration_rms_m_s2", K::Number, "m/s^2", "RMS radial acceleration of the shell accelerometers over the window"},
      {"vibration_band_rms_m_s2", K::Number, "m/s^2", "the same after the band-pass"},
      {"theta_peak_vibration_deg", K::Number, "deg", "angle of the accelerometers' largest band-passed RMS (the paper's maximum-vibration point)"},
      {"theta_peak_vibration_width_deg", K::Number, "deg", "full width at half maximum of that peak"},
      {"theta_peak_vibration_width_se_deg", K::Number, "deg", "jackknife standard error of that width over the blocks (each left out in turn)"},
      {"theta_peak_vibration_se_deg", K::Number, "deg", "standard error of theta_peak_vibration_deg from block peaks"},
      {"theta_peak_vibration4_deg", K::Number, "deg",
       "angle of the accelerometers' largest band-passed fourth moment (weights the shell's transients above the bed's steady level)"},
      {"theta_peak_vibration4_se_deg", K::Number, "deg", "standard error of theta_peak_vibration4_deg from block peaks"},
      {"theta_peak_vibration4_width_deg", K::Number, "deg", "full width at half maximum of that peak"},
      {"theta_peak_vibration4_width_se_deg", K::Number, "deg", "jackknife standard error of that width over the blocks (each left out in turn)"},
      // CollisionSpectrum (docs/collision_spectrum.md).
      {"collision_impacts", K::Count, "count", "impacts (contact onsets approaching at >= collision_min_speed_m_s) of all pair types in the window"},
      {"collision_impacts_by_pair", K::Counts, "count", "the same per pair type (ball_wall, coal_wall: shell and lifters; *_end: end walls)"},
      {"collision_impacts_out_of_range", K::Count, "count", "impacts whose normal energy lies outside the spectrum's bins (1e-9 to 1e2 J)"},
      {"collision_impact_rate_per_s", K::Number, "1/s", "impacts per second of the window"},
      {"collision_impact_power_W", K::Number, "W", "normal impact energy 1/2 m* v_n^2 of all impacts per second"},
      {"collision_min_speed_m_s", K::Number, "m/s", "slowest normal approach speed counted as an impact"},
      {"dissipation_W", K::Number, "W", "power dissipated by the contacts of the slice (dissipation_source says how it was measured)"},
      {"dissipation_source", K::Text, "",
       "contacts: summed from every contact's dashpot, friction and rolling work (DEM); balance: drive power - "
       "d(KE + PE)/dt (Bullet)"},
      {"dissipation_drive_power_W", K::Number, "W", "drive power of the slice's drum over the window's steps (torque x drum speed)"},
      {"dissipation_energy_change_W", K::Number, "W", "rate of change of the charge's kinetic + potential energy over the window"},
      {"dissipation_balance_rel_error", K::Number, "1", "(dissipation_W - dissipation_drive_power_W) / dissipation_drive_power_W (DEM)"},
      {"dissipation_ball_ball_W", K::Number, "W", "power dissipated in ball-ball contacts (DEM)"},
      {"dissipation_ball_coal_W", K::Number, "W", "power dissipated in ball-coal contacts (DEM)"},
      {"dissipation_coal_coal_W", K::Number, "W", "power dissipated in coal-coal contacts (DEM)"},
      {"dissipation_ball_wall_W", K::Number, "W", "power dissipated in ball-shell and ball-lifter contacts (DEM)"},
      {"dissipation_coal_wall_W", K::Number, "W", "power dissipated in coal-shell and coal-lifter contacts (DEM)"},
      {"dissipation_ball_end_W", K::Number, "W", "power dissipated in ball-end wall contacts (DEM)"},
      {"dissipation_coal_end_W", K::Number, "W", "power dissipated in coal-end wall contacts (DEM)"},
      // millsim analyse liggghts: the LIGGGHTS run's own facts.
      {"liggghts_dt_s", K::Number, "s", "LIGGGHTS time step"},
      {"liggghts_steps", K::Count, "count", "LIGGGHTS steps"},
      {"liggghts_ranks", K::Count, "count", "LIGGGHTS MPI ranks the run used (its log's 'on P procs')"},
      {"liggghts_ranks_from", K::Text, "", "where liggghts_ranks comes from: log.liggghts, or the export's --np when the log says nothing"},
      {"liggghts_wall_s", K::Number, "s", "LIGGGHTS loop time"},
      {"liggghts_wall_s_per_simulated_s", K::Number, "1", "LIGGGHTS wall seconds per simulated second"},
      {"liggghts_particle_steps_per_s", K::Number, "1/s", "LIGGGHTS particles times steps per wall second"},
  };
  return c;
}

const MeasureSpec* find_measurement(const std::string& name) {
  static const std::unordered_map<std::string, const MeasureSpec*> index = [] {
    std::unordered_map<std::string, const MeasureSpec*> m;
    for (const auto& s : measurement_catalogue()) m.emplace(s.name, &s);
    return m;
  }();
  const auto it = index.find(name);
  return it == index.end() ? nullptr : it->second;
}

const char* kind_name(MeasureKind k) {
  switch (k) {
    case K::Number:
      return "number";
    case K::Count:
      return "count";
    case K::Pair:
      return "pair (y, z)";
    case K::Text:
      return "text";
    case K::Flag:
      return "flag";
    case K::Counts:
      return "counts";
  }
  return "?";
}

std::string measurement_catalogue_markdown() {
  std::ostringstream o;
  o << "| name | kind | unit | meaning |\n|---|---|---|---|\n";
  for (const auto& s : measurement_catalogue())
    o << "| `" << s.name << "` | " << kind_name(s.kind) << " | " << (*s.unit ? s.unit : "-") << " | " << s.meaning << " |\n";
  return o.str();
}

}  // namespace millsim
