// The per-particle contact fields (outputs.particle_forces; docs/particle_fields.md): what both engines measure
// on a resting stack of two balls against statics, that the fields change no trajectory, that the DEM's two
// kernels give the same bits, and that the .msf and VTK files carry them.
#include <doctest/doctest.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <numbers>
#include <sstream>

#include "charge/charge.h"
#include "engine/dem/dem_engine.h"
#include "engine/dem/dem_pair_kernel.h"
#include "engine/engine.h"
#include "engine_helpers.h"
#include "io/frame_file.h"
#include "io/vtk_writer.h"
#include "scene/scene_loader.h"
#include "util/error.h"

namespace fs = std::filesystem;
using namespace millsim;

namespace {

constexpr double kG = 9.81;  // m/s^2

/// Two balls of radius r and mass m stacked on the flat stave at the bottom of the resting drum, settled for
/// `seconds`; the engine of `kind`, fields on.
std::unique_ptr<Engine> resting_stack(EngineKind kind, double r, double m, double seconds) {
  Scene s = test::collision_scene(kind, 0.3, 0.5, kG);
  s.outputs.particle_forces = true;
  s.outputs.frames_every_s = 1;
  const double R = s.mill.radius_m;
  const double z0 = -R + r + 1e-4;
  Charge c = test::charge_of({test::ball({0, 0, z0}, r, m), test::ball({0, 0, z0 + 2 * r + 1e-4}, r, m)});
  auto e = make_engine(s, c);
  const int steps = int(std::lround(seconds / e->info().dt_s));
  for (int i = 0; i < steps; ++i) e->step();
  e->complete_frame(FrameParts::all);
  return e;
}

/// The frame after `seconds` of settling of the lab mill's charge (coal included), with the scene's overrides.
Frame lab_steps(const std::vector<std::string>& sets, double seconds) {
  std::vector<std::string> all = {"charge.coal.fill_pct=3", "charge.coal.radius_m=0.006", "outputs.frames_every_s=0.1"};
  all.insert(all.end(), sets.begin(), sets.end());
  const Scene s = load_scene(MILLSIM_SCENES_DIR "/lab/lab_mill.toml", all);
  auto e = make_engine(s, build_charge(s));
  const int steps = int(std::lround(seconds / e->info().dt_s));
  for (int i = 0; i < steps; ++i) e->step();
  e->complete_frame(FrameParts::all);
  return e->frame();
}

std::string temp_path(const std::string& name) { return (fs::temp_directory_path() / ("millsim_fields_" + name)).string(); }

}  // namespace

TEST_SUITE("fields") {
  TEST_CASE("particle fields of two balls resting on the shell, both engines: weights, coordination and the Love-Weber pressure") {
    const double r = 0.025, m = 0.5;
    for (const EngineKind kind : {EngineKind::Dem, EngineKind::Bullet}) {
      INFO("engine " << (kind == EngineKind::Dem ? "dem" : "bullet"));
      const auto e = resting_stack(kind, r, m, 1.0);
      const Frame& f = e->frame();
      REQUIRE(f.contact_force_N.size() == 2);
      REQUIRE(f.normal_force_N.size() == 2);
      REQUIRE(f.pressure_Pa.size() == 2);
      // The stack has not toppled.
      CHECK(std::abs(f.position_m[1].y() - f.position_m[0].y()) < 1e-3 * r);
      CHECK(f.contacts[0] == 2);
      CHECK(f.contacts[1] == 1);
      const double w = m * kG, V = 4.0 / 3.0 * std::numbers::pi * r * r * r;
      MESSAGE(std::string(kind == EngineKind::Dem ? "dem" : "bullet") << std::setprecision(8) << ": lower ball normal " << f.normal_force_N[0] / w << " w, net " << f.contact_force_N[0] / w
                                                       << " w; upper normal " << f.normal_force_N[1] / w << " w; pressures " << f.pressure_Pa[0] * V / (w * r)
                                                       << ", " << f.pressure_Pa[1] * V / (w * r) << " w r / V (statics: 3, 1, 1, 1, 1/3)");
      // Lower ball: the wall pushes 2 w up, the upper ball w down; the net contact force holds its own weight.
      CHECK(f.normal_force_N[0] == doctest::Approx(3 * w).epsilon(1e-4));
      CHECK(f.contact_force_N[0] == doctest::Approx(w).epsilon(1e-4));
      CHECK(f.normal_force_N[1] == doctest::Approx(w).epsilon(1e-4));
      CHECK(f.contact_force_N[1] == doctest::Approx(w).epsilon(1e-4));
      // p = sum(lever x normal force) / (3 V), levers r less (half) the overlaps, ~1e-4 r here.
      CHECK(f.pressure_Pa[0] == doctest::Approx(3 * w * r / (3 * V)).epsilon(1e-3));
      CHECK(f.pressure_Pa[1] == doctest::Approx(w * r / (3 * V)).epsilon(1e-3));
    }
  }

  TEST_CASE("particle fields: without the key the frames carry none, and with it no trajectory changes (both engines)") {
    for (const std::string engine : {"dem", "bullet"}) {
      INFO("engine " << engine);
      const Frame off = lab_steps({"engine.kind=" + engine}, 0.3), on = lab_steps({"engine.kind=" + engine, "outputs.particle_forces=true"}, 0.3);
      CHECK(off.contact_force_N.empty());
      CHECK(off.normal_force_N.empty());
      CHECK(off.pressure_Pa.empty());
      REQUIRE(on.pressure_Pa.size() == on.size());
      CHECK(on.position_m == off.position_m);
      CHECK(on.velocity_m_s == off.velocity_m_s);
      CHECK(on.contacts == off.contacts);
      // A free particle carries no force; nearly every touching one does (a Bullet contact point may touch with no
      // impulse on this step).
      int touching = 0, loaded = 0, bad = 0;
      for (size_t i = 0; i < on.size(); ++i) {
        const double fields[3] = {on.contact_force_N[i], on.normal_force_N[i], on.pressure_Pa[i]};
        for (const double v : fields) bad += !(std::isfinite(v) && v >= 0) || (on.contacts[i] == 0 && v != 0);
        touching += on.contacts[i] > 0;
        loaded += on.contacts[i] > 0 && on.normal_force_N[i] > 0 && on.pressure_Pa[i] > 0;
      }
      CHECK(touching > int(on.size()) / 2);
      CHECK(loaded > 0.8 * touching);
      CHECK(bad == 0);
    }
  }

  TEST_CASE("particle fields: the DEM's vector and scalar kernels give the same bits" * doctest::skip(!dem_detail::pair_kernel_available())) {
    const Frame vec = lab_steps({"engine.kind=dem", "outputs.particle_forces=true", "engine.dem.kernel=auto"}, 0.3);
    const Frame sca = lab_steps({"engine.kind=dem", "outputs.particle_forces=true", "engine.dem.kernel=scalar"}, 0.3);
    CHECK(vec.position_m == sca.position_m);
    CHECK(vec.contact_force_N == sca.contact_force_N);
    CHECK(vec.normal_force_N == sca.normal_force_N);
    CHECK(vec.pressure_Pa == sca.pressure_Pa);
  }

  TEST_CASE("particle fields: the .msf frame and the VTK file carry contacts and fields; the reader refuses bad arrays") {
    const Frame f = lab_steps({"engine.kind=dem", "outputs.particle_forces=true"}, 0.2);
    const std::string msf = temp_path("frame.msf"), vtp = temp_path("frame.vtp");
    write_frame_binary(msf, f, "dem", "lab", "");
    const StoredFrame back = read_frame_binary(msf);
    CHECK(back.frame.contacts == f.contacts);
    CHECK(back.frame.contact_force_N == f.contact_force_N);
    CHECK(back.frame.normal_force_N == f.normal_force_N);
    CHECK(back.frame.pressure_Pa == f.pressure_Pa);
    write_particles_vtp(vtp, f, VtkEncoding::Ascii);
    std::stringstream text;
    text << std::ifstream(vtp).rdbuf();
    for (const char* name : {"contacts", "contact_force_N", "normal_force_N", "pressure_Pa"})
      CHECK_MESSAGE(text.str().find(std::string("Name=\"") + name + "\"") != std::string::npos, name);

    // The header's list, edited in place (same length, so the data stay where they are).
    std::string bytes;
    {
      std::stringstream b;
      b << std::ifstream(msf, std::ios::binary).rdbuf();
      bytes = b.str();
    }
    const auto edited = [&](const std::string& from, const std::string& to) {
      std::string b = bytes;
      const auto at = b.find(from);
      REQUIRE(at != std::string::npos);
      REQUIRE(from.size() == to.size());
      b.replace(at, from.size(), to);
      const std::string p = temp_path("edited.msf");
      std::ofstream(p, std::ios::binary) << b;
      return p;
    };
    const auto refused = [](const std::string& p) -> std::string {
      try {
        read_frame_binary(p);
      } catch (const InputError& e) {
        return e.what();
      }
      return "";
    };
    CHECK(refused(edited("\"contact_force_N\"", "\"contact_torqueN\"")).find("unknown array 'contact_torqueN'") != std::string::npos);
    CHECK(refused(edited("\"contacts\",\"contact_force_N\"", "\"contact_force_N\",\"contacts\"")).find("out of order") != std::string::npos);
    // A negative pressure: the last array's first value.
    {
      std::string b = bytes;
      const double minus_one = -1.0;
      std::memcpy(b.data() + (b.size() - 8 * f.size()), &minus_one, sizeof minus_one);
      const std::string p = temp_path("negative.msf");
      std::ofstream(p, std::ios::binary) << b;
      const std::string what = refused(p);
      CHECK(what.find("pressure_Pa") != std::string::npos);
      CHECK(what.find("allowed: a finite value >= 0") != std::string::npos);
    }
    // A file one array short of its header is refused by its size.
    {
      const std::string p = temp_path("short.msf");
      std::ofstream(p, std::ios::binary) << bytes.substr(0, bytes.size() - 8 * f.size());
      CHECK(refused(p).find("particles need") != std::string::npos);
    }
    for (const char* p : {"frame.msf", "frame.vtp", "edited.msf", "negative.msf", "short.msf"}) fs::remove(temp_path(p));
  }

  TEST_CASE("particle fields: a scene that asks for them without frames is refused, naming both keys") {
    std::string what;
    try {
      load_scene(MILLSIM_SCENES_DIR "/lab/lab_mill.toml", {"outputs.particle_forces=true", "outputs.frames_every_s=0"});
    } catch (const InputError& e) {
      what = e.what();
    }
    CHECK(what.find("outputs.particle_forces") != std::string::npos);
    CHECK(what.find("outputs.frames_every_s > 0") != std::string::npos);
  }
}
