// Hostile input: every reader of millsim refuses malformed, absurd or malicious input with exit status 2
// and a message naming the file and what is wrong, writes nothing, and never crashes, hangs or takes a
// number it did not understand. One table row per input: the command line, the expected exit status and
// a fragment of the expected message. The mutation fuzz loop is in test_fuzz.cpp.
#include <doctest/doctest.h>

#include <sys/stat.h>

#include <chrono>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "charge/charge.h"
#include "cli_helpers.h"
#include "io/frame_file.h"
#include "liggghts/liggghts_replay.h"
#include "run/calibration.h"
#include "scene/scene_loader.h"
#include "scene/scene_size.h"
#include "util/error.h"
#include "util/exit_guard.h"

using namespace millsim;
using namespace millsim::test;
namespace fs = std::filesystem;

namespace {

const std::string kLab = std::string(MILLSIM_SCENES_DIR) + "/lab/lab_mill.toml";
const std::string kPaper = std::string(MILLSIM_SCENES_DIR) + "/paper/mill.toml";
const std::string kCorpus = std::string(MILLSIM_SCENES_DIR) + "/../tests/fuzz_corpus";

void write(const std::string& path, const std::string& text) {
  fs::create_directories(fs::path(path).parent_path());
  std::ofstream(path, std::ios::binary) << text;
}

/// The corpus frame with its JSON header replaced (the particle data kept).
std::string frame_with_header(const nlohmann::json& h, const std::string& data) {
  const std::string hd = h.dump();
  std::string b = "MSFRAME1";
  const std::uint64_t n = hd.size();
  b.append(reinterpret_cast<const char*>(&n), 8);
  return b + hd + data;
}

struct Row {
  std::string name;
  std::string args;  // millsim arguments ({D} is the fixture directory)
  int status;
  std::string fragment;
};

std::string expand(std::string s, const std::string& dir) {
  for (size_t p; (p = s.find("{D}")) != std::string::npos;) s.replace(p, 3, dir);
  return s;
}

/// Files under `dir` whose name holds ".tmp" (an interrupted or failed write left behind).
std::vector<std::string> temp_files(const std::string& dir) {
  std::vector<std::string> out;
  std::error_code ec;
  for (auto it = fs::recursive_directory_iterator(dir, fs::directory_options::skip_permission_denied, ec); it != fs::recursive_directory_iterator();
       it.increment(ec)) {
    if (ec) break;
    if (it->path().filename().string().find(".tmp") != std::string::npos) out.push_back(it->path().string());
  }
  return out;
}

}  // namespace

TEST_SUITE("hostile") {
  TEST_CASE("run_guarded: every exception becomes a message and an exit status, never an abort") {
    std::ostringstream err;
    CHECK(run_guarded([] { return 0; }, err) == 0);
    CHECK(run_guarded([]() -> int { throw InputError("x.toml:3: mill.radius_m: bad"); }, err) == 2);
    CHECK(run_guarded([]() -> int { throw RunError("blew up"); }, err) == 3);
    CHECK(run_guarded([]() -> int { throw OutputError("a.csv: No space left on device"); }, err) == 3);
    CHECK(run_guarded([]() -> int { throw ToolError("ffmpeg exited with status 1"); }, err) == 5);
    CHECK(err.str().find("millsim: tool failed: ffmpeg exited with status 1") != std::string::npos);
    CHECK(run_guarded([]() -> int { throw fs::filesystem_error("open", fs::path("/a/b"), std::make_error_code(std::errc::filename_too_long)); },
                      err) == 2);
    CHECK(err.str().find("/a/b: File name too long") != std::string::npos);
    err.str("");
    CHECK(run_guarded([]() -> int { throw std::bad_alloc(); }, err) == 70);
    CHECK(err.str().find("internal error: out of memory") != std::string::npos);
    CHECK(run_guarded([]() -> int { return nlohmann::json::parse("{}").at("x").get<int>(); }, err) == 70);
    CHECK(run_guarded([]() -> int { throw 42; }, err) == 70);
    CHECK(err.str().find("please report it") != std::string::npos);
  }

  TEST_CASE("the particle-count estimate is the charge builder's count within 10 %") {
    for (const auto& [path, sets] : std::vector<std::pair<std::string, std::vector<std::string>>>{
             {kLab, {}},
             {kCorpus + "/small_mill.toml", {}},
             {kCorpus + "/classes_dem.toml", {}},
             {std::string(MILLSIM_SCENES_DIR) + "/paper/fill5.toml", {"charge.coal.radius_m=0.02"}}}) {
      CAPTURE(path);
      const Scene s = load_scene(path, sets);
      const SceneSize z = estimate_scene_size(s);
      const Charge c = build_charge(s);
      CHECK(z.balls == doctest::Approx(c.report.balls).epsilon(0.1));
      CHECK(z.coal == doctest::Approx(c.report.coal).epsilon(0.1));
      CHECK(z.lattice_sites >= double(c.report.balls + c.report.coal));
    }
  }

  TEST_CASE("table: hostile inputs to every reader, each with its exit status and message") {
    const std::string D = temp_dir("hostile");
    fs::create_directories(D);
    // --- Fixture files.
    fs::create_symlink("loop_b.toml", D + "/loop_a.toml");
    fs::create_symlink("loop_a.toml", D + "/loop_b.toml");
    const std::string long_name = std::string(300, 'n') + ".toml";
    write(D + "/inc_long.toml", "include = \"" + long_name + "\"\n");
    write(D + "/inc_loop.toml", "include = \"loop_a.toml\"\n");
    for (int i = 0; i < 100; ++i) write(D + "/chain/c" + std::to_string(i) + ".toml", "include = \"c" + std::to_string(i + 1) + ".toml\"\n");
    write(D + "/chain/c100.toml", "");
    write(D + "/cycle_a.toml", "include = \"cycle_b.toml\"\n");
    write(D + "/cycle_b.toml", "include = \"cycle_a.toml\"\n");
    {
      std::string key = "a";
      for (int i = 0; i < 50000; ++i) key += ".a";
      write(D + "/dotted.toml", key + " = 1\n");
      std::string header = "[x";
      for (int i = 0; i < 100; ++i) header += ".x";
      write(D + "/header.toml", header + "]\ny = 1\n");
    }
    write(D + "/syntax.toml", "[mill\nradius_m = 1\n");
    write(D + "/binary.toml", std::string("\x00\xff\xfe\x01[[\x80", 8));
    write(D + "/huge.toml", "# " + std::string(5u << 20, 'x') + "\n");
    fs::create_directories(D + "/adir.toml");
    write(D + "/staves.toml", "include = \"" + kLab + "\"\n[mill]\nshell_staves = 4294967332\n");
    write(D + "/unknown.toml", "include = \"" + kLab + "\"\n[mill]\ncolour = \"red\"\n");
    write(D + "/wrongtype.toml", "include = \"" + kLab + "\"\n[mill]\nlength_m = \"long\"\n");
    write(D + "/afile", "x");
    // Frames: the corpus frame and variants.
    const std::string frame = slurp(kCorpus + "/three_particles.msf");
    REQUIRE(frame.size() > 16);
    std::uint64_t hlen = 0;
    std::memcpy(&hlen, frame.data() + 8, 8);
    const nlohmann::json header = nlohmann::json::parse(frame.substr(16, hlen));
    const std::string data = frame.substr(16 + hlen);
    auto frame_variant = [&](const std::string& name, const std::function<void(nlohmann::json&)>& edit) {
      nlohmann::json h = header;
      edit(h);
      write(D + "/frames/" + name + ".msf", frame_with_header(h, data));
    };
    write(D + "/frames/good.msf", frame);
    write(D + "/frames/good.msf.tmp.1234", frame);
    write(D + "/frames/empty.msf", "");
    write(D + "/frames/magic.msf", "NOTFRAME" + frame.substr(8));
    {
      std::string f = frame;
      const std::uint64_t big = std::uint64_t(1) << 40;
      std::memcpy(f.data() + 8, &big, 8);
      write(D + "/frames/hlen.msf", f);
      f = frame;
      f[16] = '!';
      write(D + "/frames/notjson.msf", f);
      write(D + "/frames/truncated.msf", frame.substr(0, frame.size() - 5));
      f = frame;
      f[f.size() - 1] = 7;  // species of the last particle
      write(D + "/frames/species.msf", f);
      f = frame;
      const double nan = std::numeric_limits<double>::quiet_NaN();
      std::memcpy(f.data() + 16 + hlen + 9 * 8 * 3, &nan, 8);  // radius of particle 0
      write(D + "/frames/radius.msf", f);
    }
    write(D + "/frames/array.msf", frame_with_header(nlohmann::json::array({1, 2}), data));
    frame_variant("noparticles", [](auto& h) { h.erase("particles"); });
    frame_variant("particles_string", [](auto& h) { h["particles"] = "3"; });
    frame_variant("particles_huge", [](auto& h) { h["particles"] = 1000000000000000ull; });
    frame_variant("particles_negative", [](auto& h) { h["particles"] = -3; });
    frame_variant("nostep", [](auto& h) { h.erase("step"); });
    frame_variant("step_float", [](auto& h) { h["step"] = 1.5; });
    frame_variant("time_string", [](auto& h) { h["time_s"] = "soon"; });
    frame_variant("scene_long_include", [&](auto& h) { h["scene_toml"] = "include = \"" + long_name + "\"\n"; });
    // Calibrations and run summaries.
    const nlohmann::json fit = to_json(weighted_line_fit({0, 5, 10}, {330, 320, 311}, {1, 1, 1}));
    auto calibration = [&](const std::string& name, const std::function<void(nlohmann::json&)>& edit) {
      nlohmann::json c = {{"scene", "s"}, {"engine", "dem"}, {"fills_pct", {0, 5, 10}}, {"readings", nlohmann::json::object()}};
      for (const auto& r : calibration_readings()) c["readings"][r] = {{"fit", fit}, {"typical_se", 1.0}};
      edit(c);
      write(D + "/cal/" + name + "/calibration.json", c.dump());
    };
    calibration("good", [](auto&) {});
    calibration("noreadings", [](auto& c) { c.erase("readings"); });
    calibration("novar", [](auto& c) { c["readings"]["theta_B"]["fit"].erase("var_b"); });
    calibration("oktype", [](auto& c) { c["readings"]["theta_B"]["fit"]["ok"] = "yes"; });
    calibration("negvar", [](auto& c) { c["readings"]["theta_B"]["fit"]["var_b"] = -0.5; });
    calibration("fills", [](auto& c) { c["fills_pct"] = "0,5"; });
    calibration("se", [](auto& c) { c["readings"]["theta_B"]["typical_se"] = -2; });
    write(D + "/cal/notjson/calibration.json", "{\"readings\": [");
    write(D + "/runs/notjson/summary.json", "this is not JSON");
    for (const char* f : {"0", "5"})
      write(D + "/calro/runs/baseline_fill" + std::string(f) + "/summary.json", R"({"wall_s": "slow", "failed": false})");
    write(D + "/runs/wrongtype/summary.json", R"({"scene": "s", "theta_B_median_deg": "west"})");
    // LIGGGHTS cases: an exported case (the real manifest) and variants of its manifest.
    REQUIRE(run("export liggghts " + kLab + " --out " + D + "/case").status == 0);
    const nlohmann::json manifest = nlohmann::json::parse(slurp(D + "/case/millsim_case.json"));
    auto case_variant = [&](const std::string& name, const std::function<void(nlohmann::json&)>& edit) {
      nlohmann::json m = manifest;
      edit(m);
      write(D + "/cases/" + name + "/millsim_case.json", m.dump());
    };
    case_variant("dt_string", [](auto& m) { m["dt_s"] = "fast"; });
    case_variant("particles_negative", [](auto& m) { m["particles"] = -5; });
    case_variant("every_zero", [](auto& m) { m["dump_every_steps"] = 0; });
    case_variant("toml_number", [](auto& m) { m["resolved_scene_toml"] = 12; });
    case_variant("ranks_string", [](auto& m) { m["ranks"] = "four"; });
    write(D + "/cases/notjson/millsim_case.json", "[1, 2");
    // A "finished" case: dumps of the exported particles at rest and a torque file, as LIGGGHTS writes them;
    // then copies with one dump cut short in the middle of the run and with a garbage torque file.
    {
      const std::string data = slurp(D + "/case/particles.data");
      std::istringstream in(data.substr(data.find("Atoms\n\n") + 7));
      std::ostringstream atoms;
      atoms.precision(17);
      long n = 0;
      for (std::string line; std::getline(in, line) && !line.empty();) {
        std::istringstream l(line);
        long id, type;
        double dia, rho, x, y, z;
        l >> id >> type >> dia >> rho >> x >> y >> z;
        const double r = dia / 2;
        atoms << id << ' ' << type << ' ' << r << ' ' << rho * 4.0 / 3.0 * M_PI * r * r * r << ' ' << x << ' ' << y << ' ' << z << " 0 0 0 0 0 0\n";
        ++n;
      }
      REQUIRE(n == manifest["particles"].get<long>());
      const long every = manifest["dump_every_steps"].get<long>(), dumps = manifest["dumps"].get<long>();
      std::string torque_txt = "# Time-averaged data for fix torque\n";
      for (long k = 0; k < dumps; ++k) {
        write(D + "/ran/dumps/dump." + std::to_string(k * every) + ".txt",
              "ITEM: TIMESTEP\n" + std::to_string(k * every) + "\nITEM: NUMBER OF ATOMS\n" + std::to_string(n) +
                  "\nITEM: BOX BOUNDS ff ff ff\n0 1\n0 1\n0 1\nITEM: ATOMS id type radius mass x y z vx vy vz omegax omegay omegaz\n" + atoms.str());
        if (k > 0) torque_txt += std::to_string(k * every) + " 0.0\n";
      }
      write(D + "/ran/torque.txt", torque_txt);
      fs::copy_file(D + "/case/millsim_case.json", D + "/ran/millsim_case.json");
      fs::copy(D + "/ran", D + "/corrupt_dump", fs::copy_options::recursive);
      const std::string mid = D + "/corrupt_dump/dumps/dump." + std::to_string(dumps / 2 * every) + ".txt";
      const std::string text = slurp(mid);
      write(mid, text.substr(0, text.size() - 40));
      fs::copy(D + "/ran", D + "/garbage_torque", fs::copy_options::recursive);
      write(D + "/garbage_torque/torque.txt", "step torque\nhello\n");
    }
    fs::copy(D + "/case", D + "/badname", fs::copy_options::recursive);
    write(D + "/badname/dumps/dump.abc.txt", "ITEM: TIMESTEP\n0\n");
    write(D + "/badname/dumps/dump.0.txt", "ITEM: TIMESTEP\n0\n");

    const std::string set_lab = "check " + kLab + " --set ";
    const std::vector<Row> rows = {
        // Scene files and includes.
        {"missing scene", "check {D}/nosuch.toml", 2, "cannot open '{D}/nosuch.toml'"},
        {"symlink loop as SCENE", "check {D}/loop_a.toml", 2, "Too many levels of symbolic links"},
        {"name over 255 bytes", "check {D}/" + long_name, 2, "File name too long"},
        {"include of a name over 255 bytes", "check {D}/inc_long.toml", 2, "File name too long"},
        {"include of a symlink loop", "check {D}/inc_loop.toml", 2, "inc_loop.toml:1: include: cannot open"},
        {"include chain of 100 files", "check {D}/chain/c0.toml", 2, "at most 64 files deep"},
        {"include cycle", "check {D}/cycle_a.toml", 2, "includes itself (cycle)"},
        {"dotted key of 50 001 parts", "check {D}/dotted.toml", 2, "dotted.toml:1: a dotted key of more than 64 parts"},
        {"section header of 101 parts", "check {D}/header.toml", 2, "header.toml:1: a dotted key of more than 64 parts"},
        {"TOML syntax error", "check {D}/syntax.toml", 2, "syntax.toml:1: TOML syntax error"},
        {"binary garbage", "check {D}/binary.toml", 2, "binary.toml:1: TOML syntax error"},
        {"a 5 MB scene", "check {D}/huge.toml", 2, "allowed: a scene file of at most 4194304 bytes"},
        {"a directory as SCENE", "check {D}/adir.toml", 2, "cannot open '{D}/adir.toml'"},
        {"integer above 2^32 (4294967332 is 36 mod 2^32)", "check {D}/staves.toml", 2,
         "staves.toml:3: mill.shell_staves: 4294967332 does not fit an int"},
        {"unknown key", "check {D}/unknown.toml", 2, "unknown.toml:3: mill.colour: unknown key"},
        {"wrong type", "check {D}/wrongtype.toml", 2, "wrongtype.toml:3: mill.length_m: wrong type: got a string"},
        // Values and bounds on the work a scene implies.
        {"10^6 staves", set_lab + "mill.shell_staves=1000000", 2, "mill.shell_staves: 1e+06 staves is out of range; allowed: 8 <= value <= 3600"},
        {"10^9 lifters", set_lab + "mill.liner.lifters=1000000000 --set mill.liner.lifter_width_m=1e-12", 2, "mill.liner.lifters"},
        {"mill diameter 10^6 m", set_lab + "mill.diameter_m=1e6", 2, "mill.radius_m: 500000 m is out of range; allowed: 0.001 <= value <= 100 m"},
        {"negative seed", set_lab + "run.seed=-1", 2, "run.seed: -1 is negative"},
        {"negative gravity blamed on gravity", set_lab + "run.gravity_m_s2=-9.81", 2, "--set: run.gravity_m_s2: -9.81 m/s^2 is out of range"},
        {"NaN speed", set_lab + "mill.speed_rpm=nan", 2, "mill.speed_rpm"},
        {"infinite duration", set_lab + "run.duration_s=inf", 2, "run.duration_s: inf s is not allowed"},
        {"DEM step too large", set_lab + "engine.dt_s=0.1", 2, "engine.dt_s: 0.1 s is far too large"},
        {"ball diameter min > max", set_lab + "charge.ball_diameter_max_m=0.01", 2,
         "charge.ball_diameter_max_m: 0.01 m is below ball_diameter_min_m (0.02 m); allowed: a maximum diameter >= the minimum"},
        {"coal radius above R/4 (the message says R/4)", set_lab + "charge.coal.fill_pct=5 --set charge.coal.radius_m=0.07", 2,
         "allowed: radius <= R/4 = 0.0625 m"},
        {"ball classes summing to 0.5",
         set_lab + "'charge.ball_classes=[{diameter_m=0.02, mass_fraction=0.25}, {diameter_m=0.03, mass_fraction=0.25}]'", 2,
         "charge.ball_classes: the mass fractions sum to 0.5"},
        {"ball classes with commas through --set",
         set_lab + "'charge.ball_classes=[{diameter_m=0.02, mass_fraction=0.5}, {diameter_m=0.03, mass_fraction=0.5}]'", 0, "valid"},
        {"1 mm balls: 4.6 million particles", set_lab + "charge.ball_diameter_min_m=0.001 --set charge.ball_diameter_max_m=0.001", 2,
         "the scene implies about 4.65222e+06 particles (4.65222e+06 balls, 0 coal) and about 47.082 GB of memory with the bullet engine; allowed: "
         "at most "
         "run.max_particles = 2e+06"},
        {"run.max_particles raises the limit",
         set_lab + "charge.ball_diameter_min_m=0.001 --set charge.ball_diameter_max_m=0.001 --set run.max_particles=5e6", 0, "valid"},
        {"0.1 mm balls: billions", set_lab + "charge.ball_diameter_min_m=1e-4 --set charge.ball_diameter_max_m=1e-4 --set engine.kind=dem", 2,
         "particles (4.65222e+09 balls, 0 coal) and about 6127.92 GB of memory with the dem engine"},
        {"charge builder refusal names where the key was set", "charge " + kLab + " --set charge.ball_load_kg=0.001", 2,
         "--set: charge.ball_load_kg: the slice holds no ball"},
        {"spin-up longer than start-up", set_lab + "run.startup_s=0", 2,
         "run.spinup_s: 0.5 s is out of range; allowed: 0 <= value <= run.startup_s = 0 s (statistics start after the spin-up; set run.spinup_s too"},
        {"run.max_particles of 1e300", set_lab + "run.max_particles=1e300", 2, "run.max_particles"},
        // --set itself.
        {"--set with a line break", "check " + kLab + " --set $'run.seed=1\\nmill.radius_m=3'", 2, "--set: 'run.seed': the value holds a line break"},
        {"--set empty key part", set_lab + "mill..radius_m=1", 2, "empty key part"},
        {"--set key of 100 parts",
         set_lab + std::string("a") +
             [] {
               std::string k;
               for (int i = 0; i < 100; ++i) k += ".a";
               return k;
             }() +
             "=1",
         2, "a key of more than 64 parts"},
        {"--set through a value", set_lab + "mill.length_m.x=1", 2, "'length_m' is a value, not a section"},
        {"--set section located as --set KEY", set_lab + "charge.coal.radius_m=0.01", 2, "--set charge.coal.radius_m: charge.coal.fill_pct: missing"},
        {"--set integer beyond 64 bits", set_lab + "run.seed=99999999999999999999", 2, "--set: run.seed: '99999999999999999999' is not a TOML value"},
        {"--set unclosed list", set_lab + "'charge.ball_classes=[{diameter_m=0.02, mass_fraction=1}'", 2,
         "charge.ball_classes: '[{diameter_m=0.02, mass_fraction=1}' is not a TOML value"},
        {"--set without =", set_lab + "mill.radius_m", 2, "expected section.key=value"},
        // Runs: bounds checked before anything is written.
        {"step of 1e-9 s", "run " + kLab + " --set engine.dt_s=1e-9 --out {D}/out", 2, "are 2.5e+09 steps; allowed: at most run.max_steps = 1e+08"},
        {"duration 1e308 s", "run " + kLab + " --set run.duration_s=1e308 --out {D}/out", 2, "run.duration_s: settling and rotation (1e+308 s)"},
        {"DEM stiffness 1e308 N/m", "run " + kLab + " --set engine.kind=dem --set engine.dem.stiffness=constant --set engine.dem.stiffness_N_m=1e308 --out {D}/out", 2,
         "engine.dt_s: settling and rotation (2.5 s) at a step of"},
        {"timeseries every 1e-300 s", "run " + kLab + " --set outputs.timeseries_every_s=1e-300 --out {D}/out", 2,
         "--set: outputs.timeseries_every_s: 1e-300 s is below the time step of the run ("},
        {"frames every 1e-300 s", "run " + kLab + " --set outputs.frames_every_s=1e-300 --out {D}/out", 2,
         "outputs.frames_every_s: 1e-300 s is below"},
        {"--out empty", "run " + kLab + " --out ''", 2, "millsim run: --out: empty"},
        {"--out an existing unwritable directory", "run " + kLab + " --set run.duration_s=1 --out /proc/self", 2,
         "--out: cannot write into directory '/proc/self'"},
        {"--out a file", "run " + kLab + " --out {D}/afile", 2, "--out: cannot create directory '{D}/afile'"},
        {"DEM step above its limit names the file", "run " + kLab + " --set engine.kind=dem --set engine.dt_s=0.01 --out {D}/out", 2,
         "--set: engine.dt_s: 0.01 s is above the stable limit of the DEM engine"},
        // theory.
        {"theory --fill nan", "theory " + kPaper + " --fill nan --out {D}/out", 2, "--fill: 'nan' is not a finite number"},
        {"theory --fill inf", "theory " + kPaper + " --fill 0,inf --out {D}/out", 2, "--fill: 'inf' is not a finite number"},
        {"theory with g = 0", "theory " + kPaper + " --set run.gravity_m_s2=0 --out {D}/out", 2,
         "run.gravity_m_s2: 0.000000 m/s^2 gives the theory no flight"},
        // Frame files (read through millsim render when it is built, else through the reader below).
        // Calibrations and summaries (millsim estimate).
        {"calibration missing", "estimate --calibration {D}/cal/none --theta 320", 2, "{D}/cal/none/calibration.json: cannot be read"},
        {"calibration not JSON", "estimate --calibration {D}/cal/notjson --theta 320", 2, "calibration.json: not valid JSON"},
        {"calibration without readings", "estimate --calibration {D}/cal/noreadings --theta 320", 2, "calibration.json: readings: missing"},
        {"calibration fit without var_b", "estimate --calibration {D}/cal/novar --theta 320", 2,
         "calibration.json: readings.theta_B.fit.var_b: missing"},
        {"calibration fit ok of wrong type", "estimate --calibration {D}/cal/oktype --theta 320", 2,
         "readings.theta_B.fit.ok: wrong type: got a string; allowed: true or false"},
        {"calibration with a negative variance", "estimate --calibration {D}/cal/negvar --theta 320", 2,
         "readings.theta_B.fit.var_b: -0.5 is not a variance"},
        {"calibration fills of wrong type", "estimate --calibration {D}/cal/fills --theta 320", 2, "fills_pct: wrong type: got a string"},
        {"calibration typical_se negative", "estimate --calibration {D}/cal/se --theta 320", 2, "readings.theta_B.typical_se: not a standard error"},
        {"calibration good (the fixture is right)", "estimate --calibration {D}/cal/good --theta 320", 0, "theta_B = 320.00 deg"},
        {"summary.json not JSON", "estimate --calibration {D}/cal/good --run {D}/runs/notjson", 2, "summary.json: not valid JSON"},
        {"summary.json field of wrong type", "estimate --calibration {D}/cal/good --run {D}/runs/wrongtype", 2,
         "summary.json: theta_B_median_deg: wrong type: got a string"},
        {"calibrate --report-only over a summary of wrong types", "calibrate " + kLab + " --fill 0,5 --report-only --engine dem --out {D}/calro", 2,
         "calro/runs/baseline_fill0/summary.json: wall_s: wrong type: got a string"},
        {"summary.json missing", "estimate --calibration {D}/cal/good --run {D}/runs/none", 2, "summary.json: cannot be read"},
        // LIGGGHTS cases (millsim analyse liggghts).
        {"case without manifest", "analyse liggghts {D}/nosuchcase --out {D}/out", 2, "millsim_case.json: cannot be read"},
        {"manifest not JSON", "analyse liggghts {D}/cases/notjson --out {D}/out", 2, "millsim_case.json: not valid JSON"},
        {"manifest dt_s a string", "analyse liggghts {D}/cases/dt_string --out {D}/out", 2, "millsim_case.json: dt_s: wrong type: got a string"},
        {"manifest particles negative", "analyse liggghts {D}/cases/particles_negative --out {D}/out", 2, "particles: -5 is negative"},
        {"manifest dump interval 0", "analyse liggghts {D}/cases/every_zero --out {D}/out", 2,
         "dump_every_steps: 0; allowed: a dump interval >= 1 step"},
        {"manifest scene a number", "analyse liggghts {D}/cases/toml_number --out {D}/out", 2, "resolved_scene_toml: wrong type: got an integer"},
        {"manifest ranks a string", "analyse liggghts {D}/cases/ranks_string --out {D}/out", 2, "ranks: wrong type: got a string"},
        {"exported case never run", "analyse liggghts {D}/case --out {D}/out", 2, "dumps: missing; allowed: a case that has run"},
        {"unexpected dump file name", "analyse liggghts {D}/badname --out {D}/out", 2,
         "dump.abc.txt: unexpected dump file name; allowed: dump.<step>.txt"},
        {"a case that ran (the fixture is right)", "analyse liggghts {D}/ran --out {D}/ran_out", 0, "dumps of"},
        {"a dump cut short in the middle: exit 2, nothing written", "analyse liggghts {D}/corrupt_dump --out {D}/out", 2,
         "not 13 numbers; allowed: a dump of millsim's LIGGGHTS case"},
        {"a garbage torque file", "analyse liggghts {D}/garbage_torque --out {D}/out", 2, "torque.txt:1: 'step torque': expected 'step torque'"},
        {"analyse --out empty", "analyse liggghts {D}/case --out ''", 2, "--out: empty"},
        // The command line.
        {"unknown command", "frobnicate", 2, "unknown command 'frobnicate'"},
        {"run without SCENE", "run --out {D}/out", 2, "no SCENE given"},
        {"unknown option", "check " + kLab + " --frobnicate", 2, "frobnicate"},
        // A slip gets the nearest name (util/suggest.h).
        {"misspelt command", "stduy", 2, "unknown command 'stduy' (did you mean 'study'?)"},
        {"misspelt option", "run " + kLab + " --engin dem --out {D}/out", 2, "(did you mean '--engine'?)"},
        {"misspelt scene key", "run " + kLab + " --set mill.speed_frac_critcal=0.7 --out {D}/out", 2, "unknown key (did you mean 'speed_frac_critical'?)"},
        {"misspelt section", "run " + kLab + " --set outptus.tracker=true --out {D}/out", 2, "(did you mean 'outputs'?)"},
#ifdef MILLSIM_HAVE_RENDER
        {"render: frame without particles", "render {D}/frames/noparticles.msf --out {D}/out", 2, "header: particles: missing"},
        {"render: frame with absurd count", "render {D}/frames/particles_huge.msf --out {D}/out", 2,
         "header: particles: 1000000000000000 is out of range"},
        {"render: frame whose stored scene includes a long name", "render {D}/frames/scene_long_include.msf --out {D}/out", 2, "File name too long"},
        {"render: a good frame, then a bad one: nothing written", "render {D}/frames/good.msf {D}/frames/nostep.msf --out {D}/out", 2,
         "header: step: missing"},
        {"render: an unfinished .tmp.<pid> frame", "render {D}/frames/good.msf.tmp.1234 --out {D}/out", 2,
         "is a temporary file (NAME.tmp.<pid>"},
        {"render: snapshots every 1e-300 s", "run " + kLab + " --set outputs.snapshots.every_s=1e-300 --out {D}/out", 2,
         "outputs.snapshots.every_s: 1e-300 s is below"},
#endif
    };
    int checked = 0;
    for (const Row& row : rows) {
      CAPTURE(row.name);
      const std::string args = expand(row.args, D);
      const auto t0 = std::chrono::steady_clock::now();
      const Result r = run_shell("bash -c " + [&] {
        // Quote for bash -c: single quotes, with each ' as '\''.
        std::string q = "'";
        for (char c : std::string(MILLSIM_BINARY) + " " + args) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
        return q + "'";
      }());
      const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      CAPTURE(r.output);
      CHECK(r.status == row.status);
      CHECK(r.output.find(expand(row.fragment, D)) != std::string::npos);
      CHECK(wall < 20.0);  // refused before any work: no row may take long
      if (row.status == 2) {
        CHECK(r.output.find("millsim: error: ") != std::string::npos);
        CHECK_FALSE(fs::exists(D + "/out"));  // nothing written
      }
      fs::remove_all(D + "/out");
      ++checked;
    }
    fs::remove(D + "/frames/good.msf.tmp.1234");
    CHECK(temp_files(D).empty());

    // Readers called directly (frames without the renderer, LIGGGHTS dumps and torque files).
    struct ReaderRow {
      std::string name;
      std::function<void()> read;
      std::string fragment;
    };
    auto dump = [&](const std::string& name, const std::string& text) {
      write(D + "/dumps/" + name, text);
      return [p = D + "/dumps/" + name] { read_liggghts_dump(p); };
    };
    auto torque = [&](const std::string& name, const std::string& text) {
      write(D + "/torque/" + name, text);
      return [p = D + "/torque/" + name] { read_liggghts_torque(p); };
    };
    auto frame_file = [&](const std::string& name) { return [p = D + "/frames/" + name + ".msf"] { read_frame_binary(p); }; };
    const std::string atoms = "ITEM: ATOMS id type radius mass x y z vx vy vz omegax omegay omegaz\n";
    const std::vector<ReaderRow> readers = {
        {"frame: empty file", frame_file("empty"), "bad magic"},
        {"frame: wrong magic", frame_file("magic"), "bad magic"},
        {"frame: header length 2^40", frame_file("hlen"), "byte 8: header length 1099511627776 does not fit the file"},
        {"frame: header not JSON", frame_file("notjson"), "byte 16: bad frame header"},
        {"frame: header a list", frame_file("array"), "header: (top level): wrong type: got a list; allowed: an object"},
        {"frame: header without particles", frame_file("noparticles"), "header: particles: missing"},
        {"frame: particles a string", frame_file("particles_string"), "header: particles: wrong type: got a string"},
        {"frame: particles 10^15", frame_file("particles_huge"), "header: particles: 1000000000000000 is out of range; allowed: 0 to 1099511627776"},
        {"frame: particles negative", frame_file("particles_negative"), "header: particles: -3 is negative"},
        {"frame: header without step", frame_file("nostep"), "header: step: missing"},
        {"frame: step a float", frame_file("step_float"), "header: step: wrong type: got a number; allowed: an integer"},
        {"frame: time a string", frame_file("time_string"), "header: time_s: wrong type: got a string"},
        {"frame: data cut short", frame_file("truncated"), "particles: 3 particles need 267 bytes of data, the file holds 262"},
        {"frame: bad species", frame_file("species"), "particle 2: bad species"},
        {"frame: NaN radius", frame_file("radius"), "particle 0: radius nan m"},
        {"frame: a directory", [&] { read_frame_binary(D + "/adir.toml"); }, "cannot open frame file"},
        {"dump: non-numeric TIMESTEP", dump("a.txt", "ITEM: TIMESTEP\nten\n"), "a.txt:2: TIMESTEP 'ten' is not a step number"},
        {"dump: non-numeric atom count", dump("b.txt", "ITEM: TIMESTEP\n10\nITEM: NUMBER OF ATOMS\n2x\n"),
         "b.txt:4: NUMBER OF ATOMS '2x' is not a count"},
        {"dump: huge atom count", dump("c.txt", "ITEM: TIMESTEP\n10\nITEM: NUMBER OF ATOMS\n100000000000000\n" + atoms),
         "100000000000000 atoms cannot fit in"},
        {"dump: cut after its first line", dump("d.txt", "ITEM: TIMESTEP\n"), "d.txt:1: the file ends after ITEM: TIMESTEP"},
        {"dump: atoms before the step", dump("e.txt", "ITEM: NUMBER OF ATOMS\n1\n" + atoms + "1 1 0.01 0.03 0 0 0 0 0 0 0 0 0\n"),
         "ATOMS before TIMESTEP"},
        {"dump: nan is not a number", dump("f.txt", "ITEM: TIMESTEP\n1\nITEM: NUMBER OF ATOMS\n1\n" + atoms + "1 1 0.01 0.03 nan 0 0 0 0 0 0 0 0\n"),
         "f.txt:6: not 13 numbers"},
        {"dump: no atoms section", dump("g.txt", "hello\n"), "no ATOMS section"},
        {"torque: garbage", torque("t1.txt", "# header\nhello world\n"), "t1.txt:2: 'hello world': expected 'step torque'"},
        {"torque: three columns", torque("t2.txt", "10 1.5 7\n"), "t2.txt:1: '10 1.5 7': expected 'step torque'"},
        {"torque: NaN", torque("t3.txt", "10 nan\n"), "': expected 'step torque'"},
        {"torque: empty", torque("t4.txt", "# only a comment\n"), "no torque rows"},
        {"torque: missing", [&] { read_liggghts_torque(D + "/torque/none.txt"); }, "cannot be read"},
        {"calibration line: negative variance",
         [] {
           nlohmann::json j = to_json(weighted_line_fit({0, 5, 10}, {330, 320, 311}, {1, 1, 1}));
           j["var_a"] = -1;
           line_fit_from_json(JsonField(j, "cal.json", "fit"));
         },
         "cal.json: fit.var_a: -1 is not a variance"},
        {"calibration line: covariance beyond the variances",
         [] {
           nlohmann::json j = to_json(weighted_line_fit({0, 5, 10}, {330, 320, 311}, {1, 1, 1}));
           j["cov_ab"] = 1e6;
           line_fit_from_json(JsonField(j, "cal.json", "fit"));
         },
         "fit.cov_ab: |cov_ab| exceeds sqrt(var_a var_b)"},
    };
    for (const ReaderRow& row : readers) {
      CAPTURE(row.name);
      std::string what = "(no exception)";
      bool input_error = false;
      try {
        row.read();
      } catch (const InputError& e) {
        what = e.what(), input_error = true;
      } catch (const std::exception& e) {
        what = std::string("not an InputError: ") + e.what();
      }
      CAPTURE(what);
      CHECK(input_error);
      CHECK(what.find(row.fragment) != std::string::npos);
      ++checked;
    }
    CHECK_NOTHROW(read_frame_binary(D + "/frames/good.msf"));
    CHECK(checked >= 60);
    MESSAGE(checked << " hostile inputs checked");
    fs::remove_all(D);
  }

  TEST_CASE("SIGTERM ends a run like Ctrl-C: partial summary and manifest, interrupted, exit 143, no temporary files") {
    const std::string dir = temp_dir("sigterm");
    const std::string cmd = std::string("sh -c '") + MILLSIM_BINARY + " run " + kLab +
                            " --quiet --set run.duration_s=60 --set outputs.frames_every_s=0.05 --out " + dir +
                            " > /dev/null 2>&1 & pid=$!; sleep 2; kill -TERM $pid; wait $pid; echo status=$?'";
    const Result r = run_shell(cmd);
    CHECK(r.output.find("status=143") != std::string::npos);
    const std::string summary = slurp(dir + "/summary.json");
    CHECK(summary.find("\"interrupted\": true") != std::string::npos);
    CHECK(summary.find("\"partial\": true") != std::string::npos);
    CHECK(summary.find("\"signal\": \"SIGTERM\"") != std::string::npos);
    CHECK(fs::exists(dir + "/manifest.json"));
    CHECK(fs::exists(dir + "/timeseries.csv"));
    CHECK(temp_files(dir).empty());
    fs::remove_all(dir);
  }
}
