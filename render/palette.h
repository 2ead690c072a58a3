// Palette: the colours of the rendered pictures (8-bit sRGB), shared by the renderer, its overlays and
// the tests that look for them.
#pragma once

#include "render/image.h"

namespace millsim::render::palette {

inline constexpr Rgb kBackground{255, 255, 255};  ///< outside the drum
inline constexpr Rgb kInterior{226, 231, 238};    ///< the back end wall seen inside the shell
inline constexpr Rgb kStave{68, 76, 90};          ///< shell staves (the ring)
inline constexpr Rgb kLifter{200, 130, 50};       ///< lifter bars
inline constexpr Rgb kBall{165, 168, 174};        ///< steel ball, before lighting
inline constexpr Rgb kCoal{26, 24, 22};           ///< coal particle, before lighting
inline constexpr Rgb kText{20, 20, 20};           ///< caption and colour-bar labels

}  // namespace millsim::render::palette
