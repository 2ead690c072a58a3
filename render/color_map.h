// ColorMap: the speed colour scale (viridis, 5 stops linearly interpolated): dark violet at rest,
// yellow at the top of the scale.
#pragma once

#include "render/image.h"

namespace millsim::render {

/// Colour of a value at fraction f of the scale; f is clamped to [0, 1].
Rgb speed_color(double f);

}  // namespace millsim::render
