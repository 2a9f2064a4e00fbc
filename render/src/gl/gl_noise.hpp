// Private: the tiling noise texture of the "terrain" ground and the daylight sky's clouds, made
// on the CPU from a seed (integer hashing, the same bytes on every machine).
#pragma once

#include <cstdint>
#include <vector>

namespace isim::render::gl {

// size x size RGBA8 texels, tiling: R a four-octave value-noise fBm in [0, 1] (lattices of 8 to
// 64 cells across the tile); G, B its gradient along the texture's x and y, 0.5 + dR/dcell / 8
// per cell of the 8-cell octave; A an independent fBm. `size` must be a power of two >= 16.
// Throws std::invalid_argument otherwise.
std::vector<std::uint8_t> NoiseTexture(int seed, int size);

// The value of the clouds' noise, 0.65 A + 0.35 R (at unrelated places of the tile), that
// `fraction` of the tile's texels exceed: the cloud threshold for a cover fraction.
double CloudThreshold(const std::vector<std::uint8_t>& texture, int size, double fraction);

}  // namespace isim::render::gl
