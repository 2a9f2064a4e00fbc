#include "gl_noise.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace isim::render::gl {

namespace {

// A 32-bit integer hash (lowbias32, C. Wellons) of a lattice point, seed and channel -> [0, 1).
double Hash(std::uint32_t x, std::uint32_t y, std::uint32_t seed, std::uint32_t channel) {
  std::uint32_t h = x * 0x8da6b343u ^ y * 0xd8163841u ^ seed * 0xcb1ab31fu ^ channel * 0x165667b1u;
  h ^= h >> 16;
  h *= 0x7feb352du;
  h ^= h >> 15;
  h *= 0x846ca68bu;
  h ^= h >> 16;
  return (h >> 8) * (1.0 / 16777216.0);
}

// Periodic value noise with `cells` lattice cells across the unit square, at (u, v) in [0, 1).
double ValueNoise(double u, double v, int cells, std::uint32_t seed, std::uint32_t channel) {
  const double x = u * cells, y = v * cells;
  const int x0 = static_cast<int>(std::floor(x)), y0 = static_cast<int>(std::floor(y));
  const double fx = x - x0, fy = y - y0;
  const double sx = fx * fx * (3 - 2 * fx), sy = fy * fy * (3 - 2 * fy);  // smoothstep
  auto at = [&](int i, int j) {
    return Hash(static_cast<std::uint32_t>(((i % cells) + cells) % cells),
                static_cast<std::uint32_t>(((j % cells) + cells) % cells), seed,
                channel * 16u + static_cast<std::uint32_t>(cells));
  };
  const double a = at(x0, y0), b = at(x0 + 1, y0), c = at(x0, y0 + 1), d = at(x0 + 1, y0 + 1);
  return a + (b - a) * sx + (c - a) * sy + (a - b - c + d) * sx * sy;
}

double Fbm(double u, double v, std::uint32_t seed, std::uint32_t channel) {
  double sum = 0.0, amp = 0.5, norm = 0.0;
  for (int cells = 8; cells <= 64; cells *= 2, amp *= 0.5) {
    sum += amp * ValueNoise(u, v, cells, seed, channel);
    norm += amp;
  }
  return sum / norm;
}

std::uint8_t Byte(double v) {
  return static_cast<std::uint8_t>(std::lround(255.0 * std::clamp(v, 0.0, 1.0)));
}

}  // namespace

std::vector<std::uint8_t> NoiseTexture(int seed, int size) {
  if (size < 16 || (size & (size - 1)) != 0)
    throw std::invalid_argument("NoiseTexture: size must be a power of two >= 16");
  const std::uint32_t s = static_cast<std::uint32_t>(seed);
  std::vector<double> r(static_cast<std::size_t>(size) * size);
  for (int j = 0; j < size; ++j)
    for (int i = 0; i < size; ++i)
      r[j * size + i] = Fbm((i + 0.5) / size, (j + 0.5) / size, s, 0);
  // Gradient by central differences on the tiling grid, in units of the base octave's cell
  // (size / 8 texels): a slope of +-4 maps to the byte range.
  const double per_cell = size / 8.0;
  std::vector<std::uint8_t> out(4 * r.size());
  for (int j = 0; j < size; ++j)
    for (int i = 0; i < size; ++i) {
      auto R = [&](int a, int b) { return r[((b + size) % size) * size + (a + size) % size]; };
      const double gx = 0.5 * (R(i + 1, j) - R(i - 1, j)) * per_cell;
      const double gy = 0.5 * (R(i, j + 1) - R(i, j - 1)) * per_cell;
      std::uint8_t* px = &out[4 * (j * size + i)];
      px[0] = Byte(R(i, j));
      px[1] = Byte(0.5 + gx / 8.0);
      px[2] = Byte(0.5 + gy / 8.0);
      px[3] = Byte(Fbm((i + 0.5) / size, (j + 0.5) / size, s, 1));
    }
  return out;
}

double CloudThreshold(const std::vector<std::uint8_t>& tex, int size, double fraction) {
  std::vector<double> n;
  n.reserve(static_cast<std::size_t>(size) * size);
  for (int j = 0; j < size; ++j)
    for (int i = 0; i < size; ++i) {
      const int i2 = (i * 7 + 3) % size, j2 = (j * 5 + 11) % size;
      n.push_back((0.65 * tex[4 * (j * size + i) + 3] + 0.35 * tex[4 * (j2 * size + i2)]) / 255.0);
    }
  std::sort(n.begin(), n.end());
  const double q = std::clamp(1.0 - fraction, 0.0, 1.0) * (n.size() - 1);
  return n[static_cast<std::size_t>(std::lround(q))];
}

}  // namespace isim::render::gl
