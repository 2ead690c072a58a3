// Automatic values: what a scene key means when it is left at 0 (or "auto"). Each rule is written once, here,
// beside the keys of scene/scene.h; the engines and the exporters call these functions instead of deriving the
// value themselves, and the key's help text (scene/scene_schema.cpp, docs/scenes.md) names the function.
// What only a charge, the machine or an engine knows (the smallest radii, the thread count, the CPU, the
// shortest contact) comes in as an argument, so that the rules depend on nothing but the scene.
#pragma once

#include "scene/scene.h"

namespace millsim {

/// Bullet's largest automatic step. s. With the drum's exact velocity (engine.bullet.drum_velocity) the
/// paper's fill-0 slice and the lab mill give the same power, detachment, shoulder and toe from 1/500 to
/// 1/10 000 s and theta_B within its sampling noise; 1/500 s is the coarsest step of the ladder within the
/// acceptance of the converged 1/10 000 s reference on both (1/250 s is stopped by the overlap check; the
/// ladder: docs/bullet.md, "Bullet at any time step").
inline constexpr double kBulletMaxAutomaticDt_s = 1.0 / 500.0;

/// engine.dt_s = 0 under Bullet: half the smallest ball radius r_ball_min_m, and
/// engine.bullet.coal_step_fraction of the smallest coal radius r_coal_min_m, travelled at the impact speed
/// v = sqrt((omega R)^2 + 2 g R) (a fall from the shoulder to the toe), at most kBulletMaxAutomaticDt_s: a
/// first-contact overlap (~ v dt) then stays below half a ball's radius and a quarter of a coal sphere's (at
/// the default 0.25), and 10 mm coal is not pushed through. Coal takes the smaller part: in the paper scenes almost every coal
/// overlap beyond a quarter of its radius was a first contact, and heavy balls on light coal converge better
/// at the finer step (docs/bullet.md, "Coal in Bullet"). A species the charge lacks: its radius infinite
/// (an empty charge: half the scene's smallest ball diameter for the balls). s
double bullet_automatic_dt_s(const Scene& scene, double r_ball_min_m, double r_coal_min_m);
/// bullet_automatic_dt_s in words (the engine's dt rule of an automatic step).
extern const char* const kBulletAutomaticDtRule;

/// engine.bullet.solver_iterations = 0: 10 sequential-impulse iterations per step, or 20 when the charge has
/// coal. Heavy balls on light coal (mass ratio 40-150) need more: with 10 the balls crushed coal to deep
/// overlaps on the 5 % paper slice, 20 kept them shallower for little more time (docs/bullet.md, "Contacts").
int bullet_solver_iterations(const BulletSettings& bullet, bool charge_has_coal);

/// The DEM's stable step, and its automatic step (engine.dt_s = 0): engine.dem.dt_fraction x the shortest
/// contact duration shortest_contact_s of any pair the charge can form at the fastest impact (ContactTable's
/// shortest_duration_s, engine/dem_contact_model.h). s
double dem_stable_dt_s(const DemSettings& dem, double shortest_contact_s);

/// engine.dem.threads = 0: every thread OpenMP offers (available_threads: omp_get_max_threads(), all cores
/// unless OMP_NUM_THREADS says fewer).
int dem_threads(const DemSettings& dem, int available_threads);

/// The threads a Bullet step uses: engine.bullet.threads (0: every thread OpenMP offers, as dem_threads), at
/// most engine.bullet.solver_domains (the solver's domains are what runs at once; one domain: one thread).
int bullet_threads(const BulletSettings& bullet, int available_threads);

/// engine.dem.skin_m = 0: the smallest particle radius r_min_m where the radii differ by less than 2x
/// (r_max_m <= 2 r_min_m: a ball charge), half of it in a wider mixture (coal and balls). The forces do not
/// depend on it: it trades list builds against longer rows; these two ran fastest of the skins tried on the
/// paper slice (the timings: docs/dem.md, "neighbours"). m
double dem_skin_m(const DemSettings& dem, double r_min_m, double r_max_m);

/// engine.dem.skin_m = 0 in a LIGGGHTS case (millsim export liggghts): a quarter of the smallest particle
/// radius r_min_m (an empty charge, r_min_m infinite: a quarter of the mean ball radius of the scene's
/// ball sizes). m
double liggghts_skin_m(const Scene& scene, double r_min_m);

/// mill.shell.thickness_m = 0 (the vibration model's wall, docs/vibration.md): 1 % of the mill's diameter, the
/// wall of welded tube mills (35 mm for the paper's 3.5 m mill, 5 mm for a 0.5 m lab mill). m
double shell_thickness_m(const Scene& scene);

/// engine.dem.kernel = "auto": the vector kernels (four contacts at a time) where the CPU has AVX2
/// (cpu_has_avx2: dem_detail::pair_kernel_available()); "scalar", or no AVX2: one contact at a time. The
/// result is the same bit for bit.
bool dem_vector_kernel(const DemSettings& dem, bool cpu_has_avx2);

}  // namespace millsim
