// Annotations: what is drawn into a rendered picture after the charge (render/frame_renderer.h) — the
// caption, the speed colour bar, the species key, the scale bar and the rotation arrow, each where the
// view layout (render/view_layout.h) put it. Text through render/text.h. Deterministic: edges are
// anti-aliased by a fixed 4 x 4 subsampling, colours blended in integers.
#pragma once

#include "render/image.h"
#include "render/render_options.h"
#include "render/view_layout.h"

namespace millsim::render {

/// Draws every annotation the layout has room for: the caption (when the options have one), the colour
/// bar scaled to v_max (m/s, speed colouring), the species key, the scale bar and the rotation arrow.
void draw_annotations(Image& image, const ViewLayout& layout, const RenderOptions& options, double v_max_m_s);

}  // namespace millsim::render
