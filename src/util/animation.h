// Animation: a GIF or MP4 from a series of PNG pictures, through a standard tool when one is installed
// (ffmpeg, Debian package ffmpeg; or ImageMagick's convert, package imagemagick). millsim does not encode
// video itself; without either tool the animation is skipped with a note saying what to install.
#pragma once

#include <string>
#include <vector>

namespace millsim {

struct AnimationResult {
  bool written = false;  ///< the file exists (written under a temporary name, then renamed)
  std::string tool;      ///< "ffmpeg" or "convert" when written
  std::string note;      ///< why it was skipped or failed (a failed tool: how it ended and what it said)
};

/// Makes `out_path` (.gif or .mp4; .mp4 needs ffmpeg) from `pngs` in the given order at `fps` pictures per
/// second. Never throws for a missing tool or a failed encode: the result says what happened.
AnimationResult make_animation(const std::vector<std::string>& pngs, const std::string& out_path, double fps);

}  // namespace millsim
