#include "observe/tracker.h"

#include <cmath>
#include <cstdio>

#include "observe/flights_csv.h"
#include "observe/landing_classes.h"
#include "scene/shell_angle.h"
#include "util/format.h"
#include "util/stats.h"

namespace millsim {

Eigen::Vector2d ball_c_target(double R) { return Eigen::Vector2d(0.36, -1.71) * (R / 1.75); }

void Tracker::begin(const RunContext& ctx, const Frame&) {
  scene_ = &ctx.scene;
  dir_ = ctx.out_dir;
  tracker_ = run_or_own_flights(ctx, own_);
  outer_.reset();
  if (ctx.scene.outputs.tracker_outer_layer) {
    FlightTrackerSettings s = flight_tracker_settings(ctx.scene);
    s.layer = TrackerLayer::OuterBall;
    outer_ = std::make_unique<FlightTracker>(s);
  }
  if (!dir_.empty()) {
    ball_c_csv_ = std::make_unique<AtomicFile>(join_path(dir_, "ball_C.csv"));
    *ball_c_csv_ << "t_s,x_m,y_m,z_m,vx_m_s,vy_m_s,vz_m_s,contacts,theta_deg\n";
  }
}

void Tracker::observe(const Frame& f) {
  if (own_) own_->observe(f);
  if (outer_) outer_->observe(f);
  if (f.time_s < 0) return;
  if (ball_c_ < 0) {
    // Ball C: the ball nearest the paper's starting point when the drum starts to turn.
    const Eigen::Vector2d c = ball_c_target(scene_->mill.radius_m);
    double best = 1e300;
    for (int i = 0; i < f.props->balls; ++i) {
      const double d = (Eigen::Vector2d(f.position_m[i].y(), f.position_m[i].z()) - c).squaredNorm() + f.position_m[i].x() * f.position_m[i].x();
      if (d < best) {
        best = d;
        ball_c_ = i;
      }
    }
  }
  if (ball_c_ >= 0 && ball_c_csv_) {
    const auto& x = f.position_m[ball_c_];
    const auto& v = f.velocity_m_s[ball_c_];
    char buf[256];
    std::snprintf(buf, sizeof buf, "%.5f,%.5f,%.5f,%.5f,%.4f,%.4f,%.4f,%d,%.2f\n", f.time_s, x.x(), x.y(), x.z(), v.x(), v.y(), v.z(),
                  int(f.contacts[ball_c_]), wrap_rounded_deg(shell_theta_deg(x.y(), x.z()), 2));
    *ball_c_csv_ << buf;
  }
}

namespace {

std::vector<Flight> in_window(const Scene& scene, const FlightTracker& t) {
  std::vector<Flight> out;
  for (const auto& fl : t.flights())
    if (in_statistics_window(scene, fl.t_detach_s)) out.push_back(fl);
  return out;
}

/// The outer-ball layer's statistics: its flights, all-landing and toe-side medians, detachment quartiles.
void put_outer_layer(Measurements& j, const std::vector<Flight>& w) {
  const LandingSplit s = split_landings(w);
  std::vector<double> theta_B;
  for (const auto& fl : w)
    if (fl.lands_below_axis) theta_B.push_back(shell_theta_unwrapped_deg(fl.theta_B_deg));
  const LandingClassStats& toe = s.classes[size_t(LandingClass::Toe)];
  const auto wrap = shell_theta_wrapped_deg;
  j.put_count("outer_flights", s.flights);
  j.put_count("outer_flights_landing", s.landings);
  j.put_number("outer_theta_B_median_deg", wrap(median(theta_B)), median_se(iqr(theta_B), double(theta_B.size())), std::int64_t(theta_B.size()));
  j.put_number("outer_theta_B_toe_fraction", toe.fraction, toe.fraction_se, s.landings);
  j.put_number("outer_theta_B_toe_median_deg", wrap(toe.median_deg), toe.median_se_deg, toe.count);
  j.put_number("outer_detach_theta_median_deg", wrap(s.detach_median_deg), NAN, s.flights);
  j.put_number("outer_detach_theta_q1_deg", wrap(s.detach_q1_deg), NAN, s.flights);
  j.put_number("outer_detach_theta_q3_deg", wrap(s.detach_q3_deg), NAN, s.flights);
}

}  // namespace

std::vector<Flight> Tracker::window_flights() const { return in_window(*scene_, *tracker_); }

void Tracker::finish(Measurements& j, bool) {
  const std::vector<Flight> w = window_flights();
  std::vector<double> theta_B, detach_theta, detach_speed, impact, Dy, Dz, By, Bz, Gy, Gz, vGy, vGz, tf;
  // Angles are unwrapped before their statistics, so that a spread across the bottom point C (0/360 deg)
  // is not torn apart: theta_B into [90, 450) (shell_theta_unwrapped_deg: impacts lie on the falling side
  // and just past C), detachment angles into [-90, 270) (the lifting side and over the top).
  auto unwrap = [](double a, double lo) { return a < lo ? a + 360.0 : (a >= lo + 360.0 ? a - 360.0 : a); };
  // Detachment statistics over every flight; where the charge is struck (D, B, theta_B, impact speed,
  // flight time) over the flights that land below the axis (mid-air collisions with the stream excluded).
  size_t landing = 0;
  for (const auto& fl : w) {
    detach_theta.push_back(unwrap(fl.detach_theta_deg, -90.0));
    detach_speed.push_back(Eigen::Vector2d(fl.detach_v_m_s.y(), fl.detach_v_m_s.z()).norm());
    if (fl.lands_below_axis) {
      ++landing;
      theta_B.push_back(shell_theta_unwrapped_deg(fl.theta_B_deg));
      impact.push_back(fl.impact_speed_m_s);
      Dy.push_back(fl.D_m.y());
      Dz.push_back(fl.D_m.z());
      By.push_back(fl.B_m.x());
      Bz.push_back(fl.B_m.y());
      tf.push_back(fl.flight_time_s);
    }
    Gy.push_back(fl.detach_m.y());
    Gz.push_back(fl.detach_m.z());
    vGy.push_back(fl.detach_v_m_s.y());
    vGz.push_back(fl.detach_v_m_s.z());
  }
  const std::int64_t n_all = std::int64_t(w.size()), n_land = std::int64_t(landing);
  j.put_count("flights", n_all);
  j.put_count("flights_landing", n_land);
  j.put_count("flights_midair", n_all - n_land);
  j.put_count("flights_total", std::int64_t(tracker_->flights().size()));
  j.put_number("min_flight_s", tracker_->min_flight_s());
  const auto wrap = shell_theta_wrapped_deg;
  // Medians carry the standard error of a median from their IQR (util/stats.h) and their sample count.
  const auto put_median = [&](const char* name, const std::vector<double>& v, double value) {
    j.put_number(name, value, median_se(iqr(v), double(v.size())), std::int64_t(v.size()));
  };
  put_median("theta_B_median_deg", theta_B, wrap(median(theta_B)));
  j.put_number("theta_B_iqr_deg", iqr(theta_B), NAN, n_land);
  put_median("detach_theta_median_deg", detach_theta, wrap(median(detach_theta)));
  j.put_number("detach_theta_iqr_deg", iqr(detach_theta), NAN, n_all);
  put_median("detach_speed_median_m_s", detach_speed, median(detach_speed));
  put_median("impact_speed_median_m_s", impact, median(impact));
  j.put_number("impact_speed_iqr_m_s", iqr(impact), NAN, n_land);
  put_median("flight_time_median_s", tf, median(tf));
  j.put_pair("D_median_m", median(Dy), median(Dz));
  j.put_pair("D_iqr_m", iqr(Dy), iqr(Dz));
  j.put_pair("B_median_m", median(By), median(Bz));
  j.put_pair("G_median_m", median(Gy), median(Gz));
  j.put_pair("vG_median_m_s", median(vGy), median(vGz));
  put_landing_split(j, split_landings(w));
  j.put_count("ball_C", ball_c_);
  if (outer_) put_outer_layer(j, in_window(*scene_, *outer_));
  if (dir_.empty()) return;
  const auto window = [&](const Flight& fl) { return in_statistics_window(*scene_, fl.t_detach_s); };
  write_flights_csv(join_path(dir_, "flights.csv"), tracker_->flights(), window);
  if (outer_) write_flights_csv(join_path(dir_, "flights_outer_layer.csv"), outer_->flights(), window);
  if (ball_c_csv_) ball_c_csv_->commit();
}

void Tracker::save(StateWriter& w) const {
  w.put("tracker.own_flights", bool(own_));
  if (own_) own_->save(w);
  w.put("tracker.outer_layer", bool(outer_));
  if (outer_) outer_->save(w, "tracker.outer_layer_flights");
  w.put("tracker.ball_c", ball_c_);
  save_open_file(w, "tracker.ball_C_csv", ball_c_csv_);
}

void Tracker::resume(const RunContext& ctx, const Frame& f, StateReader& r) {
  begin(ctx, f);
  if (r.value<bool>("tracker.own_flights") != bool(own_)) r.fail("tracker.own_flights", "written by a run that fed its flight tracker otherwise");
  if (own_) own_->restore(r);
  if (r.value<bool>("tracker.outer_layer") != bool(outer_))
    r.fail("tracker.outer_layer", "written by a run that tracked the outer-ball layer otherwise (outputs.tracker_outer_layer)");
  if (outer_) outer_->restore(r, "tracker.outer_layer_flights");
  r.get("tracker.ball_c", ball_c_);
  if (ball_c_ >= f.props->balls) r.fail("tracker.ball_c", "ball C is not a ball of this charge");
  resume_open_file(r, "tracker.ball_C_csv", ball_c_csv_);
}

}  // namespace millsim
