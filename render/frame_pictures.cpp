#include "render/frame_pictures.h"

#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <string_view>
#include <utility>

#include "engine/drum_geometry.h"
#include "io/frame_file.h"
#include "io/input_file.h"
#include "render/frame_renderer.h"
#include "render/image.h"
#include "scene/scene_loader.h"
#include "util/animation.h"
#include "util/error.h"
#include "util/output.h"

namespace fs = std::filesystem;

namespace millsim::render {
namespace {

/// A scene of stored frames and the drum it builds.
using SceneDrum = std::pair<Scene, DrumGeometry>;

/// Refuses a file the readers' rule refuses (io/input_file.h: missing, not a regular file, the temporary
/// NAME.tmp.<pid> of an unfinished write), that is not a frame file, or named as one already in `stems`;
/// adds its stem.
void check_frame_file(const std::string& path, std::set<std::string>& stems) {
  char magic[8] = {0};
  open_input_file(path, kMaxBinaryFileBytes, "the complete .msf frame files of a run of millsim").read(magic, 8);
  if (std::string_view(magic, 8) != "MSFRAME1")
    throw InputError(path + ": not a millsim frame file (bad magic); allowed: a .msf file written by millsim run");
  if (!stems.insert(fs::path(path).stem().string()).second)
    throw InputError(path + ": a second frame named '" + fs::path(path).stem().string() + "'; the pictures would overwrite each other");
}

/// The scene and drum of every file, in order. Frames of one run share their scene: it is parsed and its
/// drum built once (`scenes` holds them, keyed by the scene's text).
std::vector<const SceneDrum*> scenes_of(const std::vector<std::string>& files, std::map<std::string, SceneDrum>& scenes) {
  std::vector<const SceneDrum*> scene_of;
  for (const auto& path : files) {
    const StoredFrame s = read_frame_binary(path);
    if (s.scene_toml.empty()) throw InputError(path + ": the frame holds no scene; allowed: .msf files written by millsim run");
    auto it = scenes.find(s.scene_toml);
    if (it == scenes.end()) {
      Scene scene = load_scene_text(s.scene_toml, path + " (scene " + s.scene_name + ")");
      DrumGeometry geom = make_drum_geometry(scene);
      it = scenes.emplace(s.scene_toml, SceneDrum{std::move(scene), std::move(geom)}).first;
    }
    scene_of.push_back(&it->second);
  }
  return scene_of;
}

/// Refuses (InputError naming the option) an animation name that is not a bare .gif or .mp4 file name, an
/// fps outside (0, 100], or fewer than two frames to animate. Nothing to check without an animation.
void check_animation(const std::string& animation, double fps, size_t frames) {
  if (animation.empty()) return;
  if (frames < 2) throw InputError("--animation: " + std::to_string(frames) + " frame file given; allowed: at least 2 frames to animate");
  const std::string ext = fs::path(animation).extension().string();
  if (ext != ".gif" && ext != ".mp4") throw InputError("--animation: '" + animation + "': allowed: a file name ending in .gif or .mp4");
  if (animation.find('/') != std::string::npos) throw InputError("--animation: '" + animation + "': allowed: a file name (it goes into --out)");
  if (!(fps > 0 && fps <= 100)) throw InputError("--fps: allowed: 0 < fps <= 100");
}

/// Makes the animation of the pictures `written`; ToolError (exit 5) when it was not written.
void animate(const FramePictures& job, const std::vector<std::string>& written, std::ostream& out) {
  const std::string path = join_path(job.out_dir, job.animation);
  const AnimationResult a = make_animation(written, path, job.fps);
  if (a.written)
    out << "wrote " << path << " (" << a.tool << ", " << written.size() << " pictures)\n";
  else  // the pictures stay (each is complete); the animation asked for is not there: its tool failed or is missing
    throw ToolError("--animation: " + path + " was not written: " + a.note + " (the " + std::to_string(written.size()) + " pictures are in " +
                    job.out_dir + ")");
}

}  // namespace

void render_frame_pictures(const FramePictures& job, std::ostream& out) {
  check_animation(job.animation, job.fps, job.files.size());
  std::set<std::string> stems;
  for (const auto& path : job.files) check_frame_file(path, stems);
  std::map<std::string, SceneDrum> scenes;
  const std::vector<const SceneDrum*> scene_of = scenes_of(job.files, scenes);
  FrameRenderer renderer(job.width_px, job.height_px);
  make_output_dir(job.out_dir);
  std::vector<std::string> written;
  for (size_t k = 0; k < job.files.size(); ++k) {
    const std::string& path = job.files[k];
    const StoredFrame s = read_frame_binary(path);
    const auto& [scene, geom] = *scene_of[k];
    RenderOptions opt = job.options;
    opt.speed_max_m_s = speed_scale_m_s(scene);
    if (job.caption) opt.caption = caption_text(scene, s.engine, s.frame.time_s);
    const std::string png = join_path(job.out_dir, fs::path(path).stem().string() + ".png");
    write_png(png, renderer.render(s.frame, geom, opt));
    out << "wrote " << png << "\n";
    written.push_back(png);
  }
  if (!job.animation.empty()) animate(job, written, out);
}

}  // namespace millsim::render
