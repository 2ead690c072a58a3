// Scene: everything that defines one simulation, parsed and validated once, then immutable.
//
// Frame of reference for all of millsim (the paper's Fig. 2): x is the mill axis, O the mill centre,
// z points up, gravity is (0, 0, -g). The lowest shell point is C = (0, 0, -R). The drum turns so that
// the shell at C moves towards -y: the charge is lifted on the -y side and falls towards +y. Its angular
// velocity vector is therefore (-omega, 0, 0).
//
// Angles on the shell (theta) are measured from C in the direction of the shell's rotation, 0-360 deg:
// a point (y, z) has theta = atan2(-y, -z) mapped to [0, 360). The paper's B = (0, 0.83, -1.54) m is at
// theta = 331.7 deg.
#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "scene/scene_enums.h"
#include "scene/size_distribution.h"

namespace millsim {

/// Particle species. Walls are not species; see WallKind.
enum class Species : std::uint8_t { Ball = 0, Coal = 1 };
inline constexpr int kSpeciesCount = 2;

/// Wall kinds of the drum.
enum class WallKind : std::uint8_t { Shell = 0, EndWall = 1 };

struct LinerMesh;

/// Liner (docs/liners.md): rectangular lifter bars on the faceted shell (lifters == 0 is a bare faceted shell), a
/// wave liner, or a triangle mesh from an STL file; the wave and STL liners are meshes (engine/liner_mesh.h) that
/// replace the staves.
struct LinerSpec {
  LinerKind kind = LinerKind::Bars;
  int lifters = 0;               ///< number of lifter bars, equally spaced round the shell (kind bars)
  double lifter_height_m = 0.0;  ///< radial height of a bar above the shell surface. m
  double lifter_width_m = 0.0;   ///< tangential width of a bar. m
  int wave_count = 0;              ///< waves round the shell (kind wave)
  double wave_amplitude_m = 0.0;   ///< crest height above the troughs, which touch the shell radius R. m
  int wave_segments = 16;          ///< flat facets per wave
  std::string stl_file;            ///< the STL file (kind stl); an absolute path once loaded
  double stl_unit_m = 1.0;         ///< metres per STL unit (0.001 for a file in mm). m
  std::string stl_checksum;        ///< FNV-1a 64 of the STL file's bytes, hex; set at load, checked when the scene gives it
  /// kind stl: the file's mesh, read and checked once when the scene is loaded (shared by the scene's copies).
  std::shared_ptr<const LinerMesh> mesh;
};

/// The shell's structure for the vibration model (outputs.vibration; observe/shell_modes.h). Defaults for a
/// 3.5 m tube mill: docs/vibration.md.
struct ShellSpec {
  double thickness_m = 0.0;          ///< steel wall thickness h (0 = automatic: shell_thickness_m). m
  double modulus_Pa = 2.06e11;       ///< Young's modulus of the shell steel. Pa
  double poisson = 0.3;              ///< Poisson's ratio. 1
  double density_kg_m3 = 7850.0;     ///< density of the shell steel. kg/m^3
  double liner_mass_kg_m2 = 470.0;   ///< liner and lifters per area of shell, carried as mass only. kg/m^2
  double damping_ratio = 0.02;       ///< modal damping ratio of every mode. 1
};

struct MillSpec {
  double radius_m = 1.75;          ///< inner shell radius R. m
  double length_m = 6.0;           ///< full mill length L (the slice stands for part of it). m
  double speed_rad_s = 1.8399;     ///< drum angular speed omega (magnitude). rad/s
  int shell_staves = 72;           ///< flat staves approximating the cylinder (inner faces at radius R)
  double stave_thickness_m = 0.1;  ///< radial thickness of a stave. m
  LinerSpec liner;
  ShellSpec shell;

  /// Critical speed sqrt(g/R). rad/s
  double critical_speed_rad_s(double gravity_m_s2) const;
  /// Effective mill volume pi R^2 L. m^3
  double volume_m3() const;
};

/// One discrete ball size class.
struct BallClass {
  double diameter_m = 0.05;    ///< ball diameter. m
  double mass_fraction = 1.0;  ///< share of the ball load's mass (classes are normalised to sum 1)
};

struct BallSpec {
  double load_kg = 38000.0;        ///< steel ball load of the full mill. kg
  double density_kg_m3 = 7800.0;   ///< steel density. kg/m^3
  double bed_porosity = 0.40;      ///< void fraction of the static ball bed (bulk volume = solid / (1 - porosity))
  bool use_classes = false;        ///< false: diameters uniform (by number) in [min, max]
  double diameter_min_m = 0.04;    ///< smallest diameter of the uniform distribution. m
  double diameter_max_m = 0.06;    ///< largest diameter of the uniform distribution. m
  std::vector<BallClass> classes;  ///< discrete classes when use_classes
  /// A cumulative size table (charge.ball_size_table); when not empty it gives the sizes (neither the range nor
  /// classes are then given). docs/size_distributions.md
  SizeTable size_table;

  /// Largest ball diameter of the distribution. m
  double largest_diameter_m() const;
  /// Smallest ball diameter of the distribution. m
  double smallest_diameter_m() const;
  /// Bulk (voids included) volume of the full mill's load. m^3
  double bulk_volume_m3() const;
};

/// The Rosin-Rammler law of a coal feed, F(d) = 1 - exp(-(d / d63)^n), cut to [diameter_min_m, diameter_max_m]
/// (charge.coal.rosin_rammler). docs/size_distributions.md
struct RosinRammlerSpec {
  bool given = false;         ///< the scene gives it
  double d63_m = 0;           ///< characteristic diameter: 63.2 % of the mass finer. m
  double n = 0;               ///< uniformity exponent (larger: narrower). 1
  double diameter_min_m = 0;  ///< smallest diameter of the cut law. m
  double diameter_max_m = 0;  ///< largest. m
  int classes = 8;            ///< size classes of equal diameter ratio it is built in
};

struct CoalSpec {
  bool present = false;           ///< false: no [charge.coal] section, no coal particles
  double fill_fraction = 0.0;     ///< fill level per the paper's Eq. (1): V_coal / (V_mill - V_ball). 1
  double radius_m = 0.01;         ///< coal particle radius (one size: no size_table, no rosin_rammler). m
  double density_kg_m3 = 1300.0;  ///< coal particle density. kg/m^3
  double bed_porosity = 0.40;     ///< void fraction of the coal bed. 1
  CoalPlacement placement = CoalPlacement::Stacked;  ///< initial packing: on top of the balls, or among them
  SizeTable size_table;           ///< a cumulative size table (charge.coal.size_table), instead of radius_m
  RosinRammlerSpec rosin_rammler;  ///< or the Rosin-Rammler law, instead of radius_m

  /// The coal's sizes as a table: size_table, or rosin_rammler's, or empty for the one radius_m.
  SizeTable sizes() const;
  /// Smallest and largest coal diameter. m
  double smallest_diameter_m() const;
  double largest_diameter_m() const;
  /// Coal particles per kilogram of the distribution (1 / the mean particle mass). 1/kg
  double particles_per_kg() const;
};

/// Contact coefficients of one pair type. The defaults follow common ball-mill DEM practice (Cleary 1998:
/// e = 0.3, mu = 0.5 for steel on steel and steel on liner); they are the scene's documented defaults.
struct PairCoefficients {
  double friction = 0.5;            ///< Coulomb sliding friction coefficient. 1
  double restitution = 0.3;         ///< normal coefficient of restitution. 1
  double rolling_friction_m = 0.0;  ///< rolling resistance lever arm (torque = mu_r_len * F_n). m
};

/// Pair types between particles and walls.
enum class PairType : std::uint8_t { BallBall = 0, BallCoal, CoalCoal, BallWall, CoalWall, BallEnd, CoalEnd };
inline constexpr int kPairTypeCount = 7;
const char* pair_type_name(PairType t);
PairType particle_pair(Species a, Species b);
PairType wall_pair(Species s, WallKind w);

struct ContactSpec {
  /// Coefficients indexed by PairType. End walls are frictionless because a slice stands for a long mill.
  std::array<PairCoefficients, kPairTypeCount> pairs{{{0.5, 0.3, 0.0},    // ball_ball
                                                      {0.5, 0.3, 0.0},    // ball_coal
                                                      {0.5, 0.3, 0.0},    // coal_coal
                                                      {0.5, 0.3, 0.0},    // ball_wall
                                                      {0.5, 0.3, 0.0},    // coal_wall
                                                      {0.0, 0.3, 0.0},    // ball_end
                                                      {0.0, 0.3, 0.0}}};  // coal_end
  const PairCoefficients& operator[](PairType t) const { return pairs[static_cast<int>(t)]; }
  PairCoefficients& operator[](PairType t) { return pairs[static_cast<int>(t)]; }
};

/// Default Young's modulus of the DEM materials. It is a numerical modulus, as in most DEM of mills, not steel's
/// 210 GPa (which would need a step ~50x shorter): chosen so that two paper-mill balls of the mean mass (0.04-0.06 m,
/// uniform by number: 0.531 kg, radius 25.33 mm) meet for 1.001 ms under the linear law at e = 0.3 and nu = 0.3
/// (k_n = 1.554e6 N/m), as the earlier fixed-contact-time rule made every mean-mass contact last 1 ms (docs/dem.md,
/// "Contact stiffness"). Pa
inline constexpr double kDefaultDemModulus_Pa = 7.1e7;

/// Elastic properties of a material for the DEM engine's contact stiffness (Bullet's bodies are rigid).
struct MaterialSpec {
  double youngs_modulus_Pa = kDefaultDemModulus_Pa;  ///< Young's modulus E. Pa
  double poisson_ratio = 0.3;                        ///< Poisson's ratio nu. 1
};

/// The three materials of a mill: balls, coal, and the liner (shell staves, lifters and end walls).
struct MaterialsSpec {
  MaterialSpec ball, coal, liner;
};

/// "bullet" or "dem" (enum_name, as a C string).
const char* engine_kind_name(EngineKind k);

/// [engine.bullet]. The keys whose 0 means "automatic" take their values from scene/automatic_values.h.
struct BulletSettings {
  int solver_iterations = 0;                         ///< sequential-impulse iterations per step (0 = automatic: bullet_solver_iterations)
  /// Automatic step (engine.dt_s = 0, bullet_automatic_dt_s): the part of the smallest coal radius that the impact
  /// speed covers in one step. A first contact overlaps by up to this part of the coal radius. 1
  double coal_step_fraction = 0.25;
  double split_penetration_threshold_m = -0.002;     ///< split impulse below this (negative) penetration. m
  double restitution_velocity_threshold_m_s = 0.05;  ///< impact speed: faster contacts get restitution and no Baumgarte. m/s
  double contact_breaking_threshold_m = 0.001;       ///< gContactBreakingThreshold. m
  double dbvt_margin_m = 0.005;                      ///< gDbvtMargin. m
  double erp = 0.2;                ///< penetration correction rate per step (m_erp2): Baumgarte above the split threshold, split impulse below. 1
  double split_turn_erp = 0.1;     ///< rotational part of the split-impulse correction. 1
  double linear_slop_m = 0.0;      ///< penetration left uncorrected (m_linearSlop). m
  Broadphase broadphase = Broadphase::Grid;  ///< "grid" (GridBroadphase), "sap" (sweep and prune) or "dbvt"
  int friction_directions = 2;     ///< 1 (Bullet's default, along the slip) or 2 (the whole tangent plane)
  /// Kinematic bodies the shell is split into (a split shell steps faster than one body: docs/bullet.md,
  /// "What Debian's Bullet 3.24 does out of the box").
  int shell_segments = 24;
  /// The drum's velocity in the contacts: "exact" (omega set on every drum body each step) or "derived"
  /// (Bullet's own: from the change of pose, which single precision quantises to 0 below ~1/2600 s for the paper drum).
  DrumVelocity drum_velocity = DrumVelocity::Exact;
  /// Spatial domains the solver's sweeps are split into (DomainSolver, src/engine/bullet/domain_solver.h): 1 is
  /// Bullet's own order; d > 1 lets d threads sweep at once and gives the same state on any number of threads.
  int solver_domains = 1;
  int threads = 0;                                       ///< threads of the solver, at most solver_domains (0 = all cores: bullet_threads)
  ThreadPolicy thread_policy = ThreadPolicy::Adaptive;  ///< as engine.dem.thread_policy: each step on 1 or all threads, whichever is faster now
};

/// [engine.dem]. The keys whose 0 (or "auto") means "automatic" take their values from scene/automatic_values.h.
struct DemSettings {
  /// The normal force law: "linear" (spring-dashpot, F = k_n delta - c_n v_n) or "hertz_mindlin" (F = 4/3 E* sqrt(R*)
  /// delta^1.5 with a delta^(1/4) dashpot and a Mindlin tangential stiffness 8 G* sqrt(R* delta)).
  DemContactLaw contact_law = DemContactLaw::Linear;
  /// How the linear law's normal stiffness is set: "modulus" (from [materials] and the pair's radii,
  /// k_n = pi E* min(r_i, r_j)^2 / (r_i + r_j), a wall pi E* r), "contact_time" (per pair type, so that
  /// mean-mass partners meet for contact_time_s) or "constant" (stiffness_N_m for every contact). Hertz-Mindlin
  /// takes its stiffness from the modulus only.
  DemStiffness stiffness = DemStiffness::Modulus;
  double contact_time_s = 1e-3;            ///< stiffness = "contact_time": duration of a mean-mass contact. s
  double stiffness_N_m = 0.0;              ///< stiffness = "constant": the normal stiffness of every contact. N/m
  double tangential_ratio = 2.0 / 7.0;     ///< linear law: k_t / k_n. 1
  double dt_fraction = 0.1;                ///< safe time step as a fraction of the shortest contact time. 1
  bool allow_unstable_dt = false;          ///< run even when dt exceeds the safe fraction (stability studies only)
  int threads = 0;                         ///< OpenMP threads (0 = all cores: dem_threads)
  ThreadPolicy thread_policy = ThreadPolicy::Adaptive;  ///< "adaptive": each step on 1 or all threads, whichever is faster now; "fixed": all
  double skin_m = 0.0;                     ///< Verlet-list skin (0 = automatic: dem_skin_m; LIGGGHTS cases liggghts_skin_m). m
  /// "auto": the contact law four contacts at a time where the CPU can (dem_vector_kernel); "scalar": one at a time.
  DemKernel kernel = DemKernel::Auto;
};

/// [engine]. engine.dt_s = 0 takes the engine's automatic step from scene/automatic_values.h.
struct EngineSpec {
  EngineKind kind = EngineKind::Bullet;
  double dt_s = 0.0;  ///< time step; 0 = the engine's automatic rule (bullet_automatic_dt_s, dem_stable_dt_s). s
  BulletSettings bullet;
  DemSettings dem;
};

struct RunSpec {
  double slice_length_m = 0.25;                 ///< axial length of the simulated slice. m
  double settle_s = 1.0;                        ///< settling time with the drum at rest (t < 0). s
  /// A bed to start from instead of settling: a frame file of this charge at rest, written with
  /// outputs.settled_bed (the run starts at t = 0), or a frame of this charge turning (frames/frame_N.msf;
  /// the run continues it from the frame's time and drum angle); "" = build and settle. With a bed
  /// settle_s is not used.
  std::string bed;
  double spinup_s = 0.5;                        ///< the drum speed ramps linearly from 0 to full over this time after t = 0. s
  double startup_s = 1.0;                       ///< rotation time before averages and statistics start (>= spinup_s). s
  double duration_s = 5.0;                      ///< rotation time (t from 0 to duration_s). s
  std::uint64_t seed = 1;                       ///< random seed of the charge builder
  double gravity_m_s2 = 9.81;                   ///< gravitational acceleration. m/s^2
  HealthAction on_health = HealthAction::Stop;  ///< what a failed health check does
  double max_overlap_rel = 0.75;  ///< health: largest allowed overlap / smaller radius (Bullet finds contacts only on overlap, ~v dt deep). 1
  double warn_overlap_p99_rel = 0.10;  ///< warn when a pair type's 99th-percentile overlap / smaller radius passes this (OverlapMeter). 1
  double max_particles = 2e6;     ///< refuse a scene whose charge would hold more particles (checked before building it)
  double max_steps = 1e8;         ///< refuse a run of more steps (settle + rotation over the step; checked before it starts)
};

struct SnapshotSpec {
  bool enabled = false;           ///< false: no [outputs.snapshots] section, no renderer
  double every_s = 0.1;           ///< simulated time between snapshots. s
  int width_px = 1280;            ///< image width. px
  int height_px = 720;            ///< image height. px
  SnapshotColor color = SnapshotColor::Species;  ///< "species" or "speed"
  double slab_m = 0.0;            ///< draw only particles with |x| < slab_m / 2 (0 = all). m
  bool caption = true;            ///< caption line with scene, fill, engine and time
};

/// The elastic shell and its accelerometers (observe/shell_vibration.h; no [outputs.vibration] section: none).
struct VibrationSpec {
  bool enabled = false;                    ///< false: no [outputs.vibration] section, no shell model
  double ceiling_hz = 1000.0;              ///< highest shell mode kept. Hz
  double sample_rate_hz = 0.0;             ///< samples per second of the model and sensors (0: 2.5 x ceiling). Hz
  int sensors = 8;                         ///< accelerometers equally spaced round the shell
  VibrationLoad load = VibrationLoad::Slice;  ///< where along the mill the slice's load acts
  double slice_at = 0.5;                   ///< the slice's centre (and the sensors') as a fraction of the mill length from a head. 1
  double band_low_hz = 100.0;              ///< band-pass lower corner. Hz
  double band_high_hz = 800.0;             ///< band-pass upper corner. Hz
  double bin_deg = 1.0;                    ///< angular bin of the RMS map. deg
  double smoothing_sigma_deg = 3.0;        ///< Gaussian smoothing of the map. deg
  double block_s = 0.5;                    ///< block length of the peak's standard error. s
  double signal_s = 1.0;                   ///< signal written to shell_vibration.csv from the window's start. s
  int psd_segment = 4096;                  ///< samples per Welch segment of the spectra (a power of two)
};

struct OutputSpec {
  double timeseries_every_s = 0.01;     ///< interval of timeseries.csv rows and torque-balance checks. s
  bool settled_bed = false;             ///< write DIR/settled_bed.msf at the end of settling (for run.bed)
  /// Interval of DIR/checkpoint.msc (0: only when interrupted). With an interval, also at the end of settling. s
  double checkpoint_every_s = 0;
  double frames_every_s = 0.0;          ///< particle frames (.msf + VTK) interval; 0 = none. s
  bool vtk = true;                      ///< also write ParaView files (particles, drum .vtp; frames.pvd) for every frame
  /// The engines also measure each particle's contact force, normal-force sum and mean stress, written into the
  /// frames (.msf, VTK) beside the contact count (Frame::contact_force_N; docs/particle_fields.md)
  bool particle_forces = false;
  VtkEncoding vtk_encoding = VtkEncoding::Binary;  ///< "binary" (appended raw arrays) or "ascii" (text)
  bool tracker = false;                 ///< outermost-ball tracker (flights.csv, ball_C.csv)
  /// Which contacts hold a riding ball and which end a flight: coal_holds (a ball touching coal has not
  /// detached; only a ball or the drum ends a flight), all (coal does both) or balls_walls (coal does neither:
  /// the rule of the studies before 2026-12-24). docs/tracker.md
  TrackerContacts tracker_contacts = TrackerContacts::CoalHolds;
  /// Also track the outermost ball layer (no ball outboard of it, so a ball carried on coal layers counts) beside
  /// the shell layer (within one diameter of the shell): flights_outer_layer.csv and the outer_* measurements.
  bool tracker_outer_layer = false;
  bool profile = false;                 ///< charge profile (profile.csv, shoulder/toe)
  bool shell_impacts = false;           ///< shell impact map (shell_impacts.csv, theta_peak_shell_deg)
  bool shell_sensor = false;            ///< synthetic shell accelerometers (shell_sensor.csv, theta_peak_sensor_deg)
  bool collision_spectrum = false;      ///< impact-energy spectra and dissipation per pair type (collision_spectrum.csv)
  /// Slowest normal approach counted as an impact: about g x contact_time_s, the speed of resting-contact chatter. m/s
  double collision_min_speed_m_s = 0.01;
  SnapshotSpec snapshots;
  VibrationSpec vibration;
};

/// The complete, validated scene. Build with load_scene(); never modified afterwards.
struct Scene {
  std::string name;           ///< file stem of the top scene file
  std::string source_path;    ///< path of the top scene file ("" for scenes built in code)
  std::string resolved_toml;  ///< the merged, resolved scene as TOML (for manifests)
  std::string title;          ///< free text for captions and reports

  MillSpec mill;
  BallSpec balls;
  CoalSpec coal;
  ContactSpec contact;
  MaterialsSpec materials;
  EngineSpec engine;
  RunSpec run;
  OutputSpec outputs;

  /// Where each key read from the files was set ("scenes/x.toml:12", "--set run.dt_s"), for the checks that
  /// run after loading (charge builder, engines, runner).
  std::map<std::string, std::string> key_locations;

  /// Fraction of critical speed omega / sqrt(g/R).
  double speed_fraction_critical() const;
  /// Simulated time of the first frame: -run.settle_s, or 0 when the run starts from a bed (a bed that is a
  /// frame of a turning charge starts the run at its own time instead: Charge::start_time_s). s
  double start_time_s() const { return run.bed.empty() ? -run.settle_s : 0.0; }
  /// Drum speed at time t: 0 while settling (t < 0), then a linear ramp over run.spinup_s to the mill's
  /// speed (a sudden start drives lifters into the resting bed at full shell speed). rad/s
  double drum_speed_at(double time_s) const;
  /// Where `key` was set, or "<top file> (default value)" ("<scene>" for scenes built in code).
  std::string where(const std::string& key) const;
};

/// Bounds of validate_scene() on the size of a scene (the work it implies); see docs/hostile_input.md.
inline constexpr double kMaxMillRadius_m = 100.0;  ///< the largest tumbling mills are ~6 m in radius
inline constexpr int kMaxStaves = 3600;            ///< 0.1 deg per stave
inline constexpr int kMaxLifters = 720;
/// A mesh liner's vertices may lie up to this many times mill.radius_m from the axis (a faceted shell's corners lie
/// outside its faces' radius: 2 % for 16 facets); farther, the file is in another unit or off the axis.
inline constexpr double kLinerRadiusAllowance = 1.02;
inline constexpr double kLatticeSitesPerParticle = 25;  ///< lattice sites the builder may scan per run.max_particles

/// A scene with the documented defaults of every section and no coal (for tests and code-built scenes):
/// Scene{} named "default". The member initialisers above are the defaults of the key table
/// (scene_schema.h, docs/scenes.md); tests/scene/test_scene.cpp checks that they agree.
Scene default_scene();

/// Maps a dotted scene key ("mill.radius_m") to where it was set ("scenes/x.toml:12"), for messages.
using KeyLocator = std::function<std::string(const std::string& key)>;

/// Checks every value of a scene against its allowed range in the key table (scene_schema.h), then the
/// cross-checks between keys (bed below the axis, slice thicker than the largest ball, ...). Throws millsim::InputError with
/// "where: key: what is wrong; allowed: ..." on the first violation. load_scene() calls it; code that
/// builds a Scene by hand calls it too. Without a locator, keys are reported at "<scene>".
void validate_scene(const Scene& s, const KeyLocator& where = {});

}  // namespace millsim
