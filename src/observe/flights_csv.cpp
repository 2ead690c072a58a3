#include "observe/flights_csv.h"

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <sstream>

#include "io/input_file.h"
#include "util/error.h"
#include "util/format.h"
#include "util/output.h"

namespace millsim {

const char* const kFlightsCsvHeader =
    "particle,radius_m,t_G_s,G_y_m,G_z_m,vG_y_m_s,vG_z_m_s,theta_G_deg,t_D_s,D_y_m,D_z_m,"
    "vD_y_m_s,vD_z_m_s,B_y_m,B_z_m,theta_B_deg,first_contact_y_m,first_contact_z_m,first_contact,flight_time_s,"
    "drop_height_m,impact_speed_m_s,impact_energy_J,lands_below_axis,in_window";

void write_flights_csv(const std::string& path, const std::vector<Flight>& flights, const std::function<bool(const Flight&)>& in_window) {
  AtomicFile csv(path);
  csv << kFlightsCsvHeader << "\n";
  for (const auto& fl : flights) {
    char buf[768];
    std::snprintf(buf, sizeof buf,
                  "%d,%.5f,%.5f,%.5f,%.5f,%.4f,%.4f,%.2f,%.5f,%.5f,%.5f,%.4f,%.4f,%.5f,%.5f,%.2f,%.5f,%.5f,%s,%.5f,%.5f,%.4f,%.5g,%d,%d\n",
                  fl.particle, fl.radius_m, fl.t_detach_s, fl.detach_m.y(), fl.detach_m.z(), fl.detach_v_m_s.y(), fl.detach_v_m_s.z(),
                  wrap_rounded_deg(fl.detach_theta_deg, 2), fl.t_D_s, fl.D_m.y(), fl.D_m.z(), fl.vD_m_s.y(), fl.vD_m_s.z(), fl.B_m.x(), fl.B_m.y(),
                  wrap_rounded_deg(fl.theta_B_deg, 2), fl.first_contact_m.y(), fl.first_contact_m.z(), fl.first_contact_wall ? "wall" : "charge",
                  fl.flight_time_s, fl.drop_height_m, fl.impact_speed_m_s, fl.impact_energy_J, fl.lands_below_axis ? 1 : 0, in_window(fl) ? 1 : 0);
    csv << buf;
  }
  csv.commit();
}

namespace {

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> out;
  std::stringstream ss(line);
  for (std::string c; std::getline(ss, c, ',');) out.push_back(c);
  if (!line.empty() && line.back() == ',') out.emplace_back();
  return out;
}

}  // namespace

std::vector<FlightRow> read_flights_csv(const std::string& path) {
  std::ifstream in = open_input_file(path, kMaxTableFileBytes, "a flights.csv written by millsim run");
  std::string header;
  if (!std::getline(in, header)) throw InputError(path + ": empty; allowed: a flights.csv written by millsim run");
  std::map<std::string, size_t> col;
  const std::vector<std::string> names = split(header);
  for (size_t i = 0; i < names.size(); ++i) col[names[i]] = i;
  for (const std::string& need : split(kFlightsCsvHeader))
    if (!col.count(need)) throw InputError(path + ":1: no column '" + need + "'; allowed: the header " + kFlightsCsvHeader);

  std::vector<FlightRow> rows;
  long line_no = 1;
  for (std::string line; std::getline(in, line);) {
    ++line_no;
    if (line.empty()) continue;
    const std::vector<std::string> v = split(line);
    if (v.size() != names.size())
      throw InputError(path + ":" + std::to_string(line_no) + ": " + std::to_string(v.size()) + " fields; allowed: " + std::to_string(names.size()) +
                       " (one per header column)");
    const auto text = [&](const char* c) -> const std::string& { return v[col.at(c)]; };
    const auto num = [&](const char* c) {
      const std::string& t = text(c);
      char* end = nullptr;
      errno = 0;
      const double x = std::strtod(t.c_str(), &end);
      if (t.empty() || end != t.c_str() + t.size() || errno == ERANGE)
        throw InputError(path + ":" + std::to_string(line_no) + ": " + c + ": '" + t + "' is not a number; allowed: a number");
      return x;
    };
    FlightRow r;
    Flight& f = r.flight;
    const double particle = num("particle");
    if (!(particle >= 0 && particle < 2147483647.0) || particle != std::floor(particle))
      throw InputError(path + ":" + std::to_string(line_no) + ": particle: '" + text("particle") + "'; allowed: a particle index >= 0");
    f.particle = int(particle);
    f.radius_m = num("radius_m");
    f.t_detach_s = num("t_G_s");
    f.detach_m = {0, num("G_y_m"), num("G_z_m")};
    f.detach_v_m_s = {0, num("vG_y_m_s"), num("vG_z_m_s")};
    f.detach_theta_deg = num("theta_G_deg");
    f.t_D_s = num("t_D_s");
    f.D_m = {0, num("D_y_m"), num("D_z_m")};
    f.vD_m_s = {0, num("vD_y_m_s"), num("vD_z_m_s")};
    f.B_m = {num("B_y_m"), num("B_z_m")};
    f.theta_B_deg = num("theta_B_deg");
    f.first_contact_m = {0, num("first_contact_y_m"), num("first_contact_z_m")};
    const std::string& fc = text("first_contact");
    if (fc != "wall" && fc != "charge")
      throw InputError(path + ":" + std::to_string(line_no) + ": first_contact: '" + fc + "'; allowed: wall, charge");
    f.first_contact_wall = fc == "wall";
    f.flight_time_s = num("flight_time_s");
    f.drop_height_m = num("drop_height_m");
    f.impact_speed_m_s = num("impact_speed_m_s");
    f.impact_energy_J = num("impact_energy_J");
    f.lands_below_axis = num("lands_below_axis") != 0;
    r.in_window = num("in_window") != 0;
    rows.push_back(r);
  }
  return rows;
}

}  // namespace millsim
