// theta printed on one branch everywhere (issue 38's rough edges: the report and Figs. 8 and 11 printed 361.4,
// a block median 438.7 and Fig. 5 1.4 for the same run): every angle of report.md and the tables is in
// [0, 360); the fits keep the branch [90, 450) inside, and the figures plot on it with ticks that read as
// the tables print.
#include <doctest/doctest.h>

#include <algorithm>
#include <filesystem>
#include <sstream>
#include <fstream>
#include <regex>

#include "cli_helpers.h"
#include "io/json_input.h"
#include "report/study_report.h"
#include "scene/scene_loader.h"
#include "util/format.h"
#include "util/plot.h"

namespace fs = std::filesystem;
using namespace millsim;
using namespace millsim::test;

namespace {

/// A study case from a committed run of the default study, its theta_B set to `theta_B_deg`.
StudyCase stored_case(const std::string& fill, double theta_B_deg, long landings = -1) {
  const std::string bench = MILLSIM_SCENES_DIR "/../bench/amd-epyc-2vcpu/study-default-bullet/runs/" + fill + "/summary.json";
  nlohmann::json j = read_json_file(bench, "a run's summary");
  j["theta_B_median_deg"] = theta_B_deg;
  if (landings >= 0) j["flights_landing"] = landings;
  StudyCase c;
  c.scene = load_scene(MILLSIM_SCENES_DIR "/paper/" + fill + ".toml");
  c.run_dir = "runs/" + fill;
  c.summary = Measurements::from_json(j, bench);
  c.fill_pct = c.scene.coal.present ? 100 * c.scene.coal.fill_fraction : 0.0;
  c.theory = theory_at_fill(c.scene, c.fill_pct / 100, CosAlphaRounding::Exact);
  return c;
}

/// The values of one column of a CSV.
std::vector<std::string> column(const std::string& path, const std::string& name) {
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);
  std::vector<std::string> head, out;
  for (std::stringstream ss(line); std::getline(ss, line, ',');) head.push_back(line);
  const size_t k = size_t(std::find(head.begin(), head.end(), name) - head.begin());
  while (std::getline(in, line)) {
    std::vector<std::string> f;
    for (std::stringstream ss(line); std::getline(ss, line, ',');) f.push_back(line);
    if (k < f.size()) out.push_back(f[k]);
  }
  return out;
}

}  // namespace

TEST_CASE("theta_text: every angle printed in [0, 360), after rounding" * doctest::test_suite("report")) {
  CHECK(theta_text(361.4) == "1.4");
  CHECK(theta_text(1.4) == "1.4");
  CHECK(theta_text(438.7) == "78.7");
  CHECK(theta_text(-0.2) == "359.8");
  CHECK(theta_text(359.96) == "0.0");  // never 360.0
  CHECK(theta_text(342.61, 2) == "342.61");
  CHECK(theta_text(NAN) == "nan");
  CHECK(theta_text(NAN, 1, "-") == "-");
}

TEST_CASE("gnuplot_theta_axis: the range of the values on the branch, ticks labelled as the tables print" * doctest::test_suite("report")) {
  const std::string a = gnuplot_theta_axis({342.6, 361.4, NAN}, 4);
  CHECK(a.find("u(x) = (x < 90 ? x + 360 : x)") != std::string::npos);
  CHECK(a.find("set yrange [338.6") != std::string::npos);
  CHECK(a.find("365.4") != std::string::npos);
  CHECK(a.find("'0' 360") != std::string::npos);  // the tick at 360 reads 0
  CHECK(a.find("'5' 365") != std::string::npos);
  CHECK(a.find("'340' 340") != std::string::npos);
  CHECK(a.find("'390'") == std::string::npos);
  // No finite value: only the function (gnuplot's own range).
  CHECK(gnuplot_theta_axis({NAN}).find("yrange") == std::string::npos);
  CHECK(gnuplot_x_range({0, 5, 10, 15}, 0.8) == "set xrange [-0.800000:15.800000]\n");
}

TEST_CASE("study report: a theta_B past C prints 1.4 in report.md and the tables, never 361.4" * doctest::test_suite("report")) {
  const std::string dir = temp_dir("study_angles");
  std::vector<StudyCase> cases{stored_case("fill0", 342.6), stored_case("fill15", 1.4, 12)};
  for (const auto& c : cases) {
    fs::create_directories(dir + "/" + c.run_dir);
    std::ofstream(dir + "/" + c.run_dir + "/ball_C.csv") << "t_s,x_m,y_m,z_m,vx_m_s,vy_m_s,vz_m_s,contacts,theta_deg\n0,0,0,-1.7,0,0,0,1,0\n1,0,0,-1.7,0,0,0,1,0\n";
  }
  StudySettings st;
  st.engine = "bullet", st.fidelity = "default";
  const std::vector<std::string> verdicts = write_study_report(dir, cases, st);
  const std::string md = slurp(dir + "/report.md");
  INFO(md.substr(0, 3000));
  CHECK(md.find("361.4") == std::string::npos);
  CHECK(md.find("| 1.4 (") != std::string::npos);    // the main table
  CHECK(md.find("15 %: 1.4 vs ") != std::string::npos);  // the verdict per fill
  // On the branch inside: 342.6 -> 1.4 is a rise of 18.8 deg, not a fall of 341.
  CHECK(md.find("the median theta_B falls as the fill level rises: does NOT hold") != std::string::npos);
  // Every angle column of table4 in [0, 360).
  for (const char* col : {"theta_B_median_deg", "theta_B_theory_deg"})
    for (const std::string& v : column(dir + "/table4_dem.csv", col)) {
      INFO(col << " = " << v);
      CHECK(std::stod(v) >= 0);
      CHECK(std::stod(v) < 360);
    }
  CHECK(column(dir + "/table4_dem.csv", "theta_B_median_deg").back() == "1.40");
  // Figs. 8 and 11 plot on the branch (u()) with ticks that read 0 at 360, and the fill axis ends near 15 %.
  if (fs::exists(dir + "/fig8_theta_sim.gp")) {
    const std::string gp = slurp(dir + "/fig8_theta_sim.gp");
    CHECK(gp.find("u(column('theta_B_median_deg'))") != std::string::npos);
    CHECK(gp.find("'0' 360") != std::string::npos);
    CHECK(gp.find("set xrange [-0.800000:15.800000]") != std::string::npos);
    CHECK(fs::file_size(dir + "/fig8_theta_sim.png") > 1000);
    // The 15 % point rests on 12 landing flights: ringed and named in the key; the 0 % one (323) is not.
    CHECK(gp.find("column('flights') < 30") != std::string::npos);
    CHECK(gp.find("from fewer than 30 landing flights") != std::string::npos);
    CHECK(column(dir + "/table4_dem.csv", "flights").back() == "12");
  }
  fs::remove_all(dir);
}
