// ViewLayout: where things go in a picture of the cross-section. The view is along the mill axis with
// +x pointing at the viewer, so the picture shows the mill frame of docs/frame.md: y to the right, z up
// (the charge is lifted on the left, the -y side, and falls to the right). Orthographic, square pixels;
// a caption band at the top when there is a caption, a colour bar at the right when colouring by speed,
// and, when asked for, a species key at the top left, a scale bar at the bottom left and a rotation arrow
// in the right margin.
#pragma once

#include <Eigen/Core>

#include "engine/drum_geometry.h"
#include "render/render_options.h"

namespace millsim::render {

/// A pixel rectangle [x0, x1) x [y0, y1), row 0 at the top. px
struct PixelRect {
  int x0 = 0, y0 = 0, x1 = 0, y1 = 0;
  bool empty() const { return x1 <= x0 || y1 <= y0; }
};

struct ViewLayout {
  int width_px = 0, height_px = 0;  ///< picture size. px
  double px_per_m = 0;              ///< scale of the cross-section. px/m
  double axis_col = 0;              ///< column of the mill axis (y = 0), pixel edges at integers. px
  double axis_row = 0;              ///< row of the mill axis (z = 0), from the top edge. px
  int text_scale = 1;               ///< font pixels are text_scale x text_scale screen pixels
  PixelRect caption;                ///< caption band (empty without a caption)
  PixelRect color_bar;              ///< the speed colour bar itself (empty unless colouring by speed)
  PixelRect species_key;            ///< the species key: two rows of a swatch and a label (empty unless asked for)
  PixelRect scale_bar;              ///< the scale bar itself, its label above it (empty unless asked for)
  double scale_bar_m = 0;           ///< the length the scale bar stands for. m
  /// The rotation arrow: an arc about the axis at this radius (0 = none: no margin for it), from
  /// arrow_from_deg to arrow_to_deg (picture angles from the +y direction, counter-clockwise positive),
  /// its head at arrow_to_deg. px, deg
  double arrow_radius_px = 0, arrow_from_deg = 0, arrow_to_deg = 0;

  /// Picture position (column, row from the top edge; pixel i spans [i, i + 1)) of a mill-frame point (y, z). px
  Eigen::Vector2d to_pixel(double y_m, double z_m) const { return {axis_col + y_m * px_per_m, axis_row - z_m * px_per_m}; }
};

/// Largest distance from the axis of any corner of the drum's staves and lifters (what must fit). m
double drum_outer_radius_m(const DrumGeometry& g);

/// The layout of a width x height picture of the drum with the given options: the drum (its outer radius
/// plus 2 %) fits below the caption band and clear of the colour bar, centred horizontally when it can be.
ViewLayout make_view_layout(const DrumGeometry& g, int width_px, int height_px, const RenderOptions& options);

}  // namespace millsim::render
