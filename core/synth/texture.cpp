#include "core/synth/texture.hpp"

#include <algorithm>
#include <cmath>

#include "core/common/hash.hpp"

namespace prism3d::synth {
namespace {

std::uint64_t hash64(std::uint64_t x) { return prism3d::splitmix64(x); }
double hash01(std::uint64_t seed, std::int64_t i, std::int64_t j) {
  return (hash64(seed ^
                 hash64(static_cast<std::uint64_t>(i) * 73856093ull ^ static_cast<std::uint64_t>(j) * 19349663ull)) >>
          11) *
         (1.0 / 9007199254740992.0);
}
double quintic(double t) { return t * t * t * (t * (t * 6 - 15) + 10); }
int wrap(std::int64_t i, int p) { return static_cast<int>(((i % p) + p) % p); }

// Value noise on a lattice of period p cells over [0,1)².
double value_noise(double u, double v, int p, std::uint64_t seed) {
  const double x = u * p, y = v * p;
  const double fx = std::floor(x), fy = std::floor(y);
  const auto ix = static_cast<std::int64_t>(fx), iy = static_cast<std::int64_t>(fy);
  const double tx = quintic(x - fx), ty = quintic(y - fy);
  auto h = [&](std::int64_t i, std::int64_t j) { return hash01(seed, wrap(i, p), wrap(j, p)); };
  const double a = h(ix, iy), b = h(ix + 1, iy), c = h(ix, iy + 1), d = h(ix + 1, iy + 1);
  return (a + (b - a) * tx) + ((c + (d - c) * tx) - (a + (b - a) * tx)) * ty;
}

Rgb mix(const Rgb& a, const Rgb& b, double t) {
  t = std::clamp(t, 0.0, 1.0);
  return {a[0] + (b[0] - a[0]) * t, a[1] + (b[1] - a[1]) * t, a[2] + (b[2] - a[2]) * t};
}
Rgb scale(const Rgb& a, double s) { return {a[0] * s, a[1] * s, a[2] * s}; }
double smooth(double e0, double e1, double x) {
  const double t = std::clamp((x - e0) / (e1 - e0), 0.0, 1.0);
  return t * t * (3 - 2 * t);
}

// Worley-like nearest-feature distance on a periodic grid (for foliage and patches): returns
// (distance to nearest point, id of its cell).
std::pair<double, std::uint64_t> cells(double u, double v, int p, std::uint64_t seed) {
  const double x = u * p, y = v * p;
  const auto ix = static_cast<std::int64_t>(std::floor(x)), iy = static_cast<std::int64_t>(std::floor(y));
  double best = 1e9;
  std::uint64_t id = 0;
  for (int dj = -1; dj <= 1; ++dj)
    for (int di = -1; di <= 1; ++di) {
      const int ci = wrap(ix + di, p), cj = wrap(iy + dj, p);
      const double px = ix + di + hash01(seed, ci, cj), py = iy + dj + hash01(seed + 1, ci, cj);
      const double d = std::hypot(px - x, py - y);
      if (d < best) {
        best = d;
        id = hash64(seed ^ (static_cast<std::uint64_t>(ci) << 20) ^ cj);
      }
    }
  return {best, id};
}

Rgb random_colour(std::uint64_t id, const Rgb& a, const Rgb& b) {
  const double t = (hash64(id) >> 11) * (1.0 / 9007199254740992.0);
  const double j = (hash64(id + 7) >> 11) * (1.0 / 9007199254740992.0);
  const double hue = (hash64(id + 13) >> 11) * (1.0 / 9007199254740992.0);
  Rgb c = mix(a, b, t);
  // A hue-rotated accent so that neighbouring patches are distinguishable in colour too.
  const Rgb accent{0.5 + 0.4 * std::cos(6.283 * hue), 0.5 + 0.4 * std::cos(6.283 * (hue + 0.33)),
                   0.5 + 0.4 * std::cos(6.283 * (hue + 0.67))};
  return mix(c, accent, 0.45 * j);
}

Rgb shade(TextureKind kind, double u, double v, std::uint64_t s, const Rgb& a, const Rgb& b) {
  switch (kind) {
    case TextureKind::kPlaster: {
      const double n = fbm(u, v, 4, 7, s);
      const double spots = smooth(0.62, 0.7, fbm(u, v, 16, 3, s + 9));
      return scale(mix(a, b, n), 1.0 - 0.25 * spots);
    }
    case TextureKind::kStone: {
      const auto [d, id] = cells(u, v, 6, s);
      const double n = fbm(u, v, 8, 6, s + 3);
      Rgb c = mix(a, b, 0.3 + 0.7 * ((hash64(id) >> 11) * (1.0 / 9007199254740992.0)));
      return scale(c, (0.65 + 0.5 * n) * (0.7 + 0.3 * smooth(0.0, 0.5, d)));
    }
    case TextureKind::kGround: {
      const double n = fbm(u, v, 8, 7, s);
      const double pebbles = smooth(0.55, 0.6, fbm(u, v, 32, 2, s + 5));
      return scale(mix(a, b, n), 0.8 + 0.35 * pebbles);
    }
    case TextureKind::kBricks: {
      const int rows = 8, cols = 4;
      const double y = v * rows;
      const int row = static_cast<int>(std::floor(y));
      const double x = u * cols + (row % 2 ? 0.5 : 0.0);
      const int col = static_cast<int>(std::floor(x));
      const double fx = x - col, fy = y - row;
      const double mortar = std::min({fx, 1 - fx, (fy)*0.5, (1 - fy) * 0.5});
      const double n = fbm(u, v, 16, 5, s);
      const Rgb brick = scale(random_colour(hash64(s + wrap(col, cols) * 31 + row * 7), a, b), 0.8 + 0.4 * n);
      const Rgb mortar_c = scale(Rgb{0.75, 0.72, 0.66}, 0.8 + 0.3 * n);
      return mix(mortar_c, brick, smooth(0.02, 0.05, mortar));
    }
    case TextureKind::kWood: {
      const double warp = fbm(u, v, 4, 4, s);
      const double r = std::hypot(u - 0.5, (v - 0.5) * 0.25) * 28 + 4 * warp;
      const double ring = 0.5 + 0.5 * std::sin(6.283 * r);
      const double grain = fbm(u * 1.0, v, 64, 3, s + 2);
      return scale(mix(a, b, std::pow(ring, 2.0)), 0.8 + 0.35 * grain);
    }
    case TextureKind::kBark: {
      const double n = fbm(u, v * 0.25, 16, 6, s);
      const double ridges = 0.5 + 0.5 * std::sin(6.283 * (u * 24 + 3 * fbm(u, v, 4, 3, s + 1)));
      return scale(mix(a, b, n), 0.55 + 0.55 * ridges);
    }
    case TextureKind::kFoliage: {
      Rgb c = scale(a, 0.5);
      for (int o = 0; o < 3; ++o) {
        const int p = 6 << o;
        const auto [d, id] = cells(u, v, p, s + o * 17);
        const double leaf = 1.0 - smooth(0.25, 0.55, d);
        const double t = (hash64(id) >> 11) * (1.0 / 9007199254740992.0);
        c = mix(c, scale(mix(a, b, t), 0.7 + 0.6 * (1 - d)), leaf * 0.85);
      }
      return scale(c, 0.75 + 0.4 * fbm(u, v, 8, 4, s + 99));
    }
    case TextureKind::kTiles: {
      const int n = 8;
      const double x = u * n, y = v * n;
      const int i = static_cast<int>(std::floor(x)), j = static_cast<int>(std::floor(y));
      const double fx = x - i, fy = y - j;
      const double grout = std::min({fx, 1 - fx, fy, 1 - fy});
      // Each tile its own mottling, tint and brightness, and soft grout: identical tiles with
      // strong grout edges are a lattice that feature matchers confuse with itself.
      const double h = hash01(s, i, j), h2 = hash01(s + 9, i, j);
      const double fine = fbm(u, v, 64, 4, s), blotch = fbm(u, v, 16, 3, s + 2);
      const Rgb base = (i + j) % 2 ? a : b, other = (i + j) % 2 ? b : a;
      const Rgb tile = scale(mix(base, other, 0.3 * h2), 0.5 + 0.5 * fine + 0.4 * (blotch - 0.5) + 0.25 * h);
      return mix(Rgb{0.45, 0.44, 0.42}, tile, smooth(0.01, 0.03, grout));
    }
    case TextureKind::kPatches: {
      const auto [d, id] = cells(u, v, 10, s);
      const auto [d2, id2] = cells(u, v, 40, s + 5);
      Rgb c = random_colour(id, a, b);
      c = mix(c, random_colour(id2, a, b), 0.3);
      return scale(c, (0.7 + 0.4 * fbm(u, v, 16, 4, s + 1)) * (0.75 + 0.25 * smooth(0.0, 0.3, d)));
    }
    case TextureKind::kMarble: {
      const double t = 0.5 + 0.5 * std::sin(6.283 * (u * 3 + 2.5 * fbm(u, v, 4, 7, s)));
      return mix(a, b, std::pow(t, 0.6));
    }
    case TextureKind::kFabric: {
      const double weave = 0.5 + 0.25 * std::sin(6.283 * u * 96) + 0.25 * std::sin(6.283 * v * 96);
      const double pattern = smooth(0.45, 0.55, fbm(u, v, 6, 4, s));
      return scale(mix(a, b, pattern), 0.75 + 0.3 * weave * fbm(u, v, 24, 3, s + 4));
    }
    case TextureKind::kSky: {
      const double clouds = smooth(0.45, 0.75, fbm(u, v, 8, 7, s));
      const Rgb sky = mix(a, b, v);
      return mix(sky, Rgb{0.93, 0.93, 0.95}, clouds * 0.85);
    }
  }
  return a;
}

}  // namespace

double fbm(double u, double v, int period, int octaves, std::uint64_t seed) {
  double sum = 0, amp = 0.5, norm = 0;
  for (int o = 0; o < octaves; ++o) {
    sum += amp * value_noise(u, v, period << o, seed + 101 * o);
    norm += amp;
    amp *= 0.5;
  }
  return sum / norm;
}

TextureImage make_texture(TextureKind kind, int size, std::uint64_t seed, const Rgb& a, const Rgb& b) {
  TextureImage t;
  t.width = t.height = size;
  t.rgb.resize(static_cast<size_t>(size) * size * 3);
  // Every texel is a pure function of its coordinates: parallel and still deterministic.
#pragma omp parallel for schedule(dynamic, 8)
  for (int y = 0; y < size; ++y)
    for (int x = 0; x < size; ++x) {
      const Rgb c = shade(kind, (x + 0.5) / size, (y + 0.5) / size, seed, a, b);
      for (int k = 0; k < 3; ++k)
        t.rgb[(static_cast<size_t>(y) * size + x) * 3 + k] =
            static_cast<std::uint8_t>(std::lround(std::clamp(c[k], 0.02, 0.98) * 255.0));
    }
  return t;
}

}  // namespace prism3d::synth
