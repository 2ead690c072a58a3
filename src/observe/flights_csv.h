// flights.csv: the tracker's flights, one row per flight, written and read back by column name.
// Columns (units in the names; angles in degrees from the shell's lowest point C in the rotation
// direction, wrapped to [0, 360); y, z in the mill's cross-section; G the detachment point, D the first
// contact with the charge below the axis, B the shell point nearest D, as in the paper; docs/outputs.md):
//   particle, radius_m, t_G_s, G_y_m, G_z_m, vG_y_m_s, vG_z_m_s, theta_G_deg,
//   t_D_s, D_y_m, D_z_m, vD_y_m_s, vD_z_m_s, B_y_m, B_z_m, theta_B_deg, first_contact_y_m, first_contact_z_m,
//   first_contact (wall | charge), flight_time_s, drop_height_m, impact_speed_m_s, impact_energy_J,
//   lands_below_axis (0 | 1), in_window (0 | 1: detached in the statistics window)
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "observe/flight_tracker.h"

namespace millsim {

/// The header line of flights.csv.
extern const char* const kFlightsCsvHeader;

/// One row of flights.csv: the flight (the fields the file holds; mass and apex are not stored) and
/// whether it detached in the statistics window.
struct FlightRow {
  Flight flight;
  bool in_window = false;
};

/// Writes flights.csv atomically; `in_window` says which flights detached in the statistics window.
void write_flights_csv(const std::string& path, const std::vector<Flight>& flights, const std::function<bool(const Flight&)>& in_window);

/// Reads a flights.csv by its header's column names (columns may come in any order; extra columns are
/// ignored). A missing column or a field that is not a number is an InputError naming the file, line and
/// column.
std::vector<FlightRow> read_flights_csv(const std::string& path);

}  // namespace millsim
