#include "observe/tracker.h"

#include <cmath>
#include <cstdio>

#include "util/format.h"
#include "util/stats.h"

namespace millsim {

const char* const kFlightsCsvHeader =
    "particle,radius_m,t_detach_s,detach_y_m,detach_z_m,detach_vy_m_s,detach_vz_m_s,detach_theta_deg,t_D_s,D_y_m,D_z_m,"
    "vD_y_m_s,vD_z_m_s,B_y_m,B_z_m,theta_B_deg,first_contact_y_m,first_contact_z_m,first_contact,flight_time_s,"
    "drop_height_m,impact_speed_m_s,impact_energy_J,lands_below_axis,in_window";

Eigen::Vector2d ball_c_target(double R) { return Eigen::Vector2d(0.36, -1.71) * (R / 1.75); }

void Tracker::begin(const RunContext& ctx, const Frame&) {
  scene_ = &ctx.scene;
  dir_ = ctx.out_dir;
  FlightTrackerSettings s;
  s.shell_radius_m = ctx.scene.mill.radius_m;
  s.gravity_m_s2 = ctx.scene.run.gravity_m_s2;
  tracker_ = std::make_unique<FlightTracker>(s);
  if (!dir_.empty()) {
    ball_c_csv_ = std::make_unique<AtomicFile>(join_path(dir_, "ball_C.csv"));
    *ball_c_csv_ << "t_s,x_m,y_m,z_m,vx_m_s,vy_m_s,vz_m_s,contacts,theta_deg\n";
  }
}

void Tracker::observe(const Frame& f) {
  tracker_->observe(f);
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
                  int(f.contacts[ball_c_]), std::fmod(std::atan2(-x.y(), -x.z()) * 180 / M_PI + 360, 360.0));
    *ball_c_csv_ << buf;
  }
}

std::vector<Flight> Tracker::window_flights() const {
  std::vector<Flight> out;
  for (const auto& fl : tracker_->flights())
    if (in_statistics_window(*scene_, fl.t_detach_s)) out.push_back(fl);
  return out;
}

void Tracker::finish(nlohmann::json& j, bool) {
  const std::vector<Flight> w = window_flights();
  std::vector<double> theta_B, detach_theta, detach_speed, impact, Dy, Dz, By, Bz, Gy, Gz, vGy, vGz, tf;
  // Angles are unwrapped before their statistics, so that a spread across the bottom point C (0/360 deg)
  // is not torn apart: theta_B into [90, 450) (impacts lie on the falling side and just past C),
  // detachment angles into [-90, 270) (the lifting side and over the top).
  auto unwrap = [](double a, double lo) { return a < lo ? a + 360.0 : (a >= lo + 360.0 ? a - 360.0 : a); };
  // Detachment statistics over every flight; where the charge is struck (D, B, theta_B, impact speed,
  // flight time) over the flights that land below the axis (mid-air collisions with the stream excluded).
  size_t landing = 0;
  for (const auto& fl : w) {
    detach_theta.push_back(unwrap(fl.detach_theta_deg, -90.0));
    detach_speed.push_back(Eigen::Vector2d(fl.detach_v_m_s.y(), fl.detach_v_m_s.z()).norm());
    if (fl.lands_below_axis) {
      ++landing;
      theta_B.push_back(unwrap(fl.theta_B_deg, 90.0));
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
  const auto num = json_number;
  j["flights"] = w.size();
  j["flights_landing"] = landing;
  j["flights_midair"] = w.size() - landing;
  j["flights_total"] = tracker_->flights().size();
  j["min_flight_s"] = tracker_->min_flight_s();
  auto wrap = [](double a) { return std::fmod(a + 360.0, 360.0); };
  j["theta_B_median_deg"] = num(wrap(median(theta_B)));
  j["theta_B_iqr_deg"] = num(iqr(theta_B));
  j["detach_theta_median_deg"] = num(wrap(median(detach_theta)));
  j["detach_theta_iqr_deg"] = num(iqr(detach_theta));
  j["detach_speed_median_m_s"] = num(median(detach_speed));
  j["impact_speed_median_m_s"] = num(median(impact));
  j["impact_speed_iqr_m_s"] = num(iqr(impact));
  j["flight_time_median_s"] = num(median(tf));
  j["D_median_m"] = {num(median(Dy)), num(median(Dz))};
  j["D_iqr_m"] = {num(iqr(Dy)), num(iqr(Dz))};
  j["B_median_m"] = {num(median(By)), num(median(Bz))};
  j["G_median_m"] = {num(median(Gy)), num(median(Gz))};
  j["vG_median_m_s"] = {num(median(vGy)), num(median(vGz))};
  j["ball_C"] = ball_c_;
  if (dir_.empty()) return;
  AtomicFile csv(join_path(dir_, "flights.csv"));
  csv << kFlightsCsvHeader << "\n";
  for (const auto& fl : tracker_->flights()) {
    char buf[768];
    std::snprintf(buf, sizeof buf,
                  "%d,%.5f,%.5f,%.5f,%.5f,%.4f,%.4f,%.2f,%.5f,%.5f,%.5f,%.4f,%.4f,%.5f,%.5f,%.2f,%.5f,%.5f,%s,%.5f,%.5f,%.4f,%.5g,%d,%d\n",
                  fl.particle, fl.radius_m, fl.t_detach_s, fl.detach_m.y(), fl.detach_m.z(), fl.detach_v_m_s.y(), fl.detach_v_m_s.z(),
                  fl.detach_theta_deg, fl.t_D_s, fl.D_m.y(), fl.D_m.z(), fl.vD_m_s.y(), fl.vD_m_s.z(), fl.B_m.x(), fl.B_m.y(),
                  fl.theta_B_deg, fl.first_contact_m.y(), fl.first_contact_m.z(), fl.first_contact_wall ? "wall" : "charge",
                  fl.flight_time_s, fl.drop_height_m, fl.impact_speed_m_s, fl.impact_energy_J, fl.lands_below_axis ? 1 : 0,
                  in_statistics_window(*scene_, fl.t_detach_s) ? 1 : 0);
    csv << buf;
  }
  csv.commit();
  if (ball_c_csv_) ball_c_csv_->commit();
}

}  // namespace millsim
