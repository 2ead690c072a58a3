// FramePictures: `millsim render`'s pictures of stored particle frames (.msf, io/frame_file.h), each drawn
// as the snapshots of a run look (the frame's scene sets the drum, the speed scale and the caption), to
// DIR/<frame name>.png, and optionally an animation of them in the order given (util/animation.h).
#pragma once

#include <ostream>
#include <string>
#include <vector>

#include "render/render_options.h"

namespace millsim::render {

/// What to draw and where.
struct FramePictures {
  std::vector<std::string> files;  ///< the .msf frame files, in the animation's order
  std::string out_dir;             ///< the pictures' directory (made when everything has been checked)
  int width_px = 1280;             ///< picture width. px
  int height_px = 720;             ///< picture height. px
  RenderOptions options;           ///< colouring and slab; the speed scale and caption come from each frame's scene
  bool caption = true;             ///< a caption line (scene title, fill level, engine, simulated time)
  std::string animation;           ///< "" = none; else a .gif or .mp4 file name, made in out_dir
  double fps = 10;                 ///< pictures per second of the animation
};

/// Draws every file to out_dir/<stem>.png, printing "wrote PATH" a picture on `out`, then the animation.
/// The animation is checked first (a bare .gif or .mp4 file name, 0 < fps <= 100), then every file (it
/// exists, is not the temporary of an unfinished write, is a frame file holding its scene, and has a stem
/// no other file has) and every scene parsed before anything is written, so a refusal (InputError) leaves
/// nothing behind. Throws RunError, the pictures kept, when the animation
/// asked for could not be made.
void render_frame_pictures(const FramePictures& job, std::ostream& out);

}  // namespace millsim::render
