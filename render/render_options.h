// RenderOptions: what a picture of a frame shows (colouring, axial slab, caption), and how a run's
// scene sets them, so that snapshots during a run and `millsim render` afterwards look the same.
#pragma once

#include <string>

#include "scene/scene.h"

namespace millsim::render {

/// How particles are coloured: the scene's outputs.snapshots.color enum (Species, Speed; scene/scene_enums.h).
using ColorMode = SnapshotColor;

struct RenderOptions {
  ColorMode color = ColorMode::Species;  ///< steel grey and coal black, or a speed colour scale with a bar
  double slab_m = 0.0;                   ///< draw only particles with |x| < slab_m / 2 (0 = all). m
  double speed_max_m_s = 0.0;            ///< top of the speed scale (0 = the frame's fastest particle). m/s
  std::string caption;                   ///< caption line at the top ("" = none)
  bool species_key = false;              ///< a key of the species colours (steel ball, coal) at the top left; species colouring only
  double scale_bar_m = 0.0;              ///< length of a scale bar at the bottom left (0 = none; nice_scale_bar_m picks one). m
  bool rotation_arrow = false;           ///< an arrow beside the shell in the drum's direction of rotation (clockwise as seen)
};

/// Parses "species" or "speed"; throws InputError("where: 'x' is not allowed; allowed: species, speed").
ColorMode parse_color_mode(const std::string& text, const std::string& where);

/// Top of the speed scale for a scene: the impact speed of a ball falling from the shoulder,
/// sqrt((omega R)^2 + 2 g R) (6.7 m/s in the paper's mill). m/s
double speed_scale_m_s(const Scene& scene);

/// A scale-bar length for a drum of radius R: the largest 1, 2 or 5 x 10^k m not above 0.3 R (0.5 m for
/// the paper's R = 1.75 m, 0.05 m for the lab mill's 0.25 m). m
double nice_scale_bar_m(double radius_m);

/// Options from the scene's [outputs.snapshots] (colour and slab; the speed scale from speed_scale_m_s).
/// The caption is left empty; set it per frame with caption_text() when the spec asks for one.
RenderOptions options_from_scene(const Scene& scene);

/// The caption line: "title | fill 15 % | bullet | t = 1.500 s" (fill per the paper's Eq. (1); "balls only"
/// without coal; "settling" while t < 0).
std::string caption_text(const Scene& scene, const std::string& engine, double time_s);

}  // namespace millsim::render
