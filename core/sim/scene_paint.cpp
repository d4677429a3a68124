#include "core/sim/scene_paint.h"

#include <algorithm>
#include <cmath>

#include "core/sim/texture.h"

namespace egonav::sim {

namespace {

constexpr float kTwoPi = 6.2831853f;

struct Rgb {
  float r, g, b;
};

Rgb Mix(Rgb a, Rgb b, float t) { return {a.r + (b.r - a.r) * t, a.g + (b.g - a.g) * t, a.b + (b.b - a.b) * t}; }
Rgb Scale(Rgb a, float s) { return {a.r * s, a.g * s, a.b * s}; }

Rgb Hsv(float h, float s, float v) {
  h = h - std::floor(h);
  float i = std::floor(h * 6.0f), f = h * 6.0f - i;
  float p = v * (1 - s), q = v * (1 - s * f), t = v * (1 - s * (1 - f));
  switch (static_cast<int>(i) % 6) {
    case 0: return {v, t, p};
    case 1: return {q, v, p};
    case 2: return {p, v, t};
    case 3: return {p, q, v};
    case 4: return {t, p, v};
    default: return {v, p, q};
  }
}

Rgb RandomColor(Rng& rng, float s_lo = 0.4f, float s_hi = 0.9f, float v_lo = 0.3f, float v_hi = 0.95f) {
  return Hsv(static_cast<float>(rng.Uniform()), static_cast<float>(rng.Uniform(s_lo, s_hi)),
             static_cast<float>(rng.Uniform(v_lo, v_hi)));
}

void Put(PaintTarget& t, int x, int y, Rgb c, float emission = 0) {
  size_t i = static_cast<size_t>(y) * t.width + x;
  t.albedo[3 * i] = c.r;
  t.albedo[3 * i + 1] = c.g;
  t.albedo[3 * i + 2] = c.b;
  t.emission[i] = emission;
}

// Calls fn(x, y, u_m, z_m) for the texels of a rectangle given in metres
// (u along the width, z = height above the bottom for walls: v flipped).
template <typename Fn>
void ForRect(PaintTarget& t, float u0, float u1, float z0, float z1, bool v_is_height, Fn fn) {
  const float sx = t.width / t.width_m, sy = t.height / t.height_m;
  float v0 = v_is_height ? t.height_m - z1 : z0, v1 = v_is_height ? t.height_m - z0 : z1;
  int x0 = std::max(0, static_cast<int>(std::floor(u0 * sx))), x1 = std::min(t.width, static_cast<int>(std::ceil(u1 * sx)));
  int y0 = std::max(0, static_cast<int>(std::floor(v0 * sy))), y1 = std::min(t.height, static_cast<int>(std::ceil(v1 * sy)));
  for (int y = y0; y < y1; ++y)
    for (int x = x0; x < x1; ++x) {
      float u = (x + 0.5f) / sx, v = (y + 0.5f) / sy;
      float z = v_is_height ? t.height_m - v : v;
      if (u < u0 || u >= u1 || z < z0 || z >= z1) continue;
      fn(x, y, u, z);
    }
}

// Wood grain: rings along u, bent by noise, with fine fibres.
Rgb WoodAt(float u, float v, Rgb base, uint32_t seed, float ring_per_m) {
  float warp = Fbm(u * 1.3f, v * 7.0f, 3, seed);
  float rings = 0.5f + 0.5f * std::sin(kTwoPi * (v * ring_per_m + 4.0f * warp));
  float fibre = Fbm(u * 9.0f, v * 90.0f, 3, seed + 11u);
  float knot = Fbm(u * 3.0f, v * 3.0f, 2, seed + 23u);
  float s = 0.78f + 0.16f * rings + 0.18f * (fibre - 0.5f) - 0.15f * std::max(0.0f, knot - 0.72f) * 4.0f;
  return Scale(base, s);
}

Rgb RandomWoodColor(Rng& rng) {
  static const Rgb kWoods[] = {{0.72f, 0.53f, 0.34f}, {0.55f, 0.36f, 0.22f}, {0.42f, 0.27f, 0.17f},
                               {0.80f, 0.66f, 0.48f}, {0.62f, 0.40f, 0.27f}};
  Rgb c = kWoods[rng.UniformInt(0, 4)];
  return Scale(c, static_cast<float>(rng.Uniform(0.9, 1.1)));
}

// Fine multi-scale noise multiplied into every surface so that no region is flat.
float Grain(float u, float v, uint32_t seed, float amount) {
  return 1.0f + amount * (Fbm(u * 40.0f, v * 40.0f, 3, seed) - 0.5f);
}

void PaintPoster(PaintTarget& t, Rng& rng, float u0, float u1, float z0, float z1) {
  const uint32_t seed = static_cast<uint32_t>(rng.Next());
  const int kind = rng.UniformInt(0, 3);
  const float frame = static_cast<float>(rng.Uniform(0.01, 0.03));
  const Rgb frame_color = rng.Bernoulli(0.5) ? Rgb{0.08f, 0.08f, 0.09f} : RandomWoodColor(rng);
  const Rgb bg = RandomColor(rng, 0.1f, 0.6f, 0.5f, 0.95f);
  struct Shape {
    int type;
    float cx, cz, a, b;
    Rgb color;
  };
  std::vector<Shape> shapes;
  const float w = u1 - u0, h = z1 - z0;
  int n_shapes = kind == 0 ? rng.UniformInt(12, 30) : rng.UniformInt(4, 10);
  for (int i = 0; i < n_shapes; ++i)
    shapes.push_back({rng.UniformInt(0, 2), u0 + w * static_cast<float>(rng.Uniform()),
                      z0 + h * static_cast<float>(rng.Uniform()), w * static_cast<float>(rng.Uniform(0.03, 0.25)),
                      h * static_cast<float>(rng.Uniform(0.03, 0.25)), RandomColor(rng)});
  const Rgb pal_a = RandomColor(rng), pal_b = RandomColor(rng), pal_c = RandomColor(rng);
  const float horizon = static_cast<float>(rng.Uniform(0.3, 0.6));
  ForRect(t, u0, u1, z0, z1, true, [&](int x, int y, float u, float z) {
    if (u < u0 + frame || u > u1 - frame || z < z0 + frame || z > z1 - frame) {
      Put(t, x, y, Scale(frame_color, 0.9f + 0.2f * Fbm(u * 60, z * 60, 2, seed)));
      return;
    }
    float lu = (u - u0) / w, lz = (z - z0) / h;
    Rgb c = bg;
    if (kind == 0 || kind == 3) {
      for (const Shape& s : shapes) {
        float du = (u - s.cx) / s.a, dz = (z - s.cz) / s.b;
        bool inside = s.type == 0 ? du * du + dz * dz < 1.0f
                      : s.type == 1 ? std::abs(du) < 1.0f && std::abs(dz) < 1.0f
                                    : dz > -1.0f && dz < 1.0f && std::abs(du) < (1.0f - dz) * 0.5f;
        if (inside) c = s.color;
      }
      if (kind == 3) {  // grid lines over the shapes: a map or a chart
        float gu = lu * 12.0f, gz = lz * 16.0f;
        if (gu - std::floor(gu) < 0.06f || gz - std::floor(gz) < 0.06f) c = Scale(c, 0.55f);
      }
    } else if (kind == 1) {  // a "photo": landscape colours, then rows of text
      if (lz > 0.3f) {
        float n = Fbm(lu * 6.0f, lz * 6.0f, 5, seed);
        float sky = lz > horizon + 0.25f * (n - 0.5f) ? 1.0f : 0.0f;
        c = sky > 0 ? Mix(pal_a, Rgb{0.9f, 0.92f, 0.95f}, lz) : Mix(pal_b, pal_c, n);
        c = Scale(c, 0.8f + 0.4f * Fbm(lu * 30.0f, lz * 30.0f, 3, seed + 5u));
      } else {
        int row = static_cast<int>(lz * 40.0f);
        float in_row = lz * 40.0f - row;
        int word = static_cast<int>(lu * 25.0f + Hash01(row, 0, seed) * 10.0f);
        bool ink = in_row > 0.25f && in_row < 0.75f && Hash01(word, row, seed) > 0.3f && lu > 0.08f && lu < 0.92f;
        c = ink ? Rgb{0.1f, 0.1f, 0.12f} : Rgb{0.93f, 0.92f, 0.88f};
      }
    } else {  // abstract paint strokes
      float n = Fbm(lu * 4.0f, lz * 4.0f, 5, seed);
      float m = Fbm(lu * 9.0f + 3.0f, lz * 2.0f, 4, seed + 9u);
      c = Mix(Mix(pal_a, pal_b, n), pal_c, m > 0.55f ? 1.0f : 0.0f);
      for (const Shape& s : shapes) {
        float du = (u - s.cx) / s.a, dz = (z - s.cz) / s.b;
        if (du * du + dz * dz < 1.0f && du * du + dz * dz > 0.6f) c = s.color;
      }
    }
    Put(t, x, y, c);
  });
}

}  // namespace

void PaintTarget::Resize(int w, int h, float w_m, float h_m) {
  width = w;
  height = h;
  width_m = w_m;
  height_m = h_m;
  albedo.assign(static_cast<size_t>(w) * h * 3, 0.5f);
  emission.assign(static_cast<size_t>(w) * h, 0.0f);
}

void PaintSurface(Material material, uint32_t seed, bool v_is_height, PaintTarget& t) {
  Rng rng(seed);
  const Rgb wood = RandomWoodColor(rng);
  const Rgb paint = RandomColor(rng, 0.15f, 0.6f, 0.45f, 0.9f);
  const Rgb fabric = RandomColor(rng, 0.3f, 0.7f, 0.25f, 0.7f);
  const float ring_per_m = static_cast<float>(rng.Uniform(15, 40));
  ForRect(t, 0, t.width_m, 0, t.height_m, v_is_height, [&](int x, int y, float u, float z) {
    float v = v_is_height ? t.height_m - z : z;
    Rgb c{0.5f, 0.5f, 0.5f};
    switch (material) {
      case Material::kWood: c = WoodAt(u, v, wood, seed, ring_per_m); break;
      case Material::kDark: c = Scale(WoodAt(u, v, wood, seed, ring_per_m), 0.45f); break;
      case Material::kFabric: {
        float weave = Fbm(u * 70.0f, v * 70.0f, 2, seed);
        float blotch = Fbm(u * 3.0f, v * 3.0f, 3, seed + 3u);
        float seam = std::abs(std::sin(kTwoPi * u / 0.65f)) < 0.04f ? 0.6f : 1.0f;
        c = Scale(fabric, (0.75f + 0.3f * weave + 0.2f * (blotch - 0.5f)) * seam);
        break;
      }
      case Material::kPainted:
        c = Scale(paint, 0.9f + 0.15f * Fbm(u * 8.0f, v * 8.0f, 4, seed));
        break;
      case Material::kDrawers: {
        // Drawers stacked along z (v_is_height) with gaps and round knobs.
        float drawer_h = std::max(0.15f, t.height_m / 3.0f);
        float zz = z / drawer_h - std::floor(z / drawer_h);
        float knob_du = u - 0.5f * t.width_m, knob_dz = (zz - 0.55f) * drawer_h;
        c = Scale(paint, 0.9f + 0.15f * Fbm(u * 8.0f, v * 8.0f, 4, seed));
        if (zz < 0.03f || u < 0.01f || u > t.width_m - 0.01f) c = Scale(c, 0.35f);
        if (knob_du * knob_du + knob_dz * knob_dz < 0.0004f) c = {0.75f, 0.7f, 0.55f};
        break;
      }
      case Material::kBooks: {
        // Shelf boards every shelf_m; books with random widths, heights and colours.
        const float shelf_m = 0.36f;
        int shelf = static_cast<int>(z / shelf_m);
        float zs = z - shelf * shelf_m;
        if (zs < 0.02f || u < 0.02f || u > t.width_m - 0.02f) {
          c = WoodAt(u, v, wood, seed, ring_per_m);
          break;
        }
        // Book boundaries: cumulative widths from a hash per shelf (2-5 cm).
        float pos = u / 0.035f + Hash01(shelf, 7, seed) * 10.0f;
        int book = static_cast<int>(std::floor(pos));
        float wobble = Hash01(book, shelf, seed + 1u);
        float in_book = pos - book;
        float height = 0.2f + 0.12f * Hash01(book, shelf, seed + 2u);
        bool gap = Hash01(book, shelf, seed + 3u) < 0.08f;
        if (gap || zs > height) {
          c = Scale(wood, 0.25f);  // the dark back of the shelf
        } else {
          Rgb book_c = Hsv(Hash01(book, shelf, seed + 4u), 0.35f + 0.5f * wobble, 0.25f + 0.6f * Hash01(book, shelf, seed + 5u));
          float edge = in_book < 0.06f || in_book > 0.94f ? 0.5f : 1.0f;
          float label = std::abs(zs - height * 0.7f) < 0.015f ? 1.6f : 1.0f;
          c = Scale(book_c, edge * label);
        }
        break;
      }
      case Material::kRedApple:
      case Material::kGreenApple:
      case Material::kOrange: {
        // Lat-long: u = longitude in [0, 2 pi), v = colatitude in [0, pi].
        float lon = u, colat = v;
        float streak = Fbm(lon * 6.0f, colat * 1.5f, 4, seed);
        float speck = Hash01(static_cast<int>(lon * 60), static_cast<int>(colat * 60), seed) > 0.93f ? 1.0f : 0.0f;
        if (material == Material::kRedApple) {
          c = Mix(Rgb{0.55f, 0.04f, 0.05f}, Rgb{0.85f, 0.55f, 0.12f}, std::clamp((streak - 0.45f) * 2.5f, 0.0f, 1.0f));
          c = Mix(c, Rgb{0.95f, 0.85f, 0.5f}, 0.5f * speck);
        } else if (material == Material::kGreenApple) {
          c = Mix(Rgb{0.35f, 0.62f, 0.12f}, Rgb{0.7f, 0.78f, 0.2f}, std::clamp((streak - 0.4f) * 2.0f, 0.0f, 1.0f));
          c = Mix(c, Rgb{0.85f, 0.9f, 0.6f}, 0.4f * speck);
        } else {
          float dimple = Fbm(lon * 40.0f, colat * 40.0f, 2, seed);
          c = Scale(Rgb{0.95f, 0.48f, 0.05f}, 0.85f + 0.25f * dimple);
        }
        if (colat < 0.18f) c = material == Material::kOrange ? Rgb{0.3f, 0.35f, 0.1f} : Rgb{0.25f, 0.18f, 0.08f};
        break;
      }
      default: break;
    }
    if (material < Material::kRedApple) c = Scale(c, Grain(u, v, seed + 99u, 0.12f));
    Put(t, x, y, c);
  });
}

void PaintWall(uint32_t seed, const std::vector<WallFeature>& features, PaintTarget& t) {
  Rng rng(seed);
  const Rgb paint = RandomColor(rng, 0.05f, 0.35f, 0.7f, 0.95f);
  const Rgb skirting = rng.Bernoulli(0.5) ? Rgb{0.92f, 0.92f, 0.9f} : RandomWoodColor(rng);
  const float skirting_m = 0.09f;
  const uint32_t s = static_cast<uint32_t>(rng.Next());
  ForRect(t, 0, t.width_m, 0, t.height_m, true, [&](int x, int y, float u, float z) {
    Rgb c;
    if (z < skirting_m) {
      c = Scale(skirting, z > skirting_m - 0.01f ? 0.7f : 0.95f + 0.1f * Fbm(u * 50, z * 50, 2, s));
    } else {
      // Paint with a roller texture, faint stains, fine speckle.
      float stain = Fbm(u * 1.5f, z * 1.5f, 4, s);
      float roller = Fbm(u * 25.0f, z * 8.0f, 3, s + 1u);
      float speck = Fbm(u * 120.0f, z * 120.0f, 2, s + 2u);
      c = Scale(paint, 0.84f + 0.16f * stain + 0.08f * roller + 0.1f * (speck - 0.5f));
    }
    Put(t, x, y, c);
  });
  // Door and window.
  for (const WallFeature& f : features) {
    if (f.kind == WallFeature::kDoor) {
      const Rgb door = RandomWoodColor(rng);
      ForRect(t, f.u0 - 0.06f, f.u1 + 0.06f, 0, f.z1 + 0.06f, true, [&](int x, int y, float u, float z) {
        bool in_leaf = u >= f.u0 && u < f.u1 && z < f.z1;
        Rgb c = in_leaf ? WoodAt(z, u, door, s + 5u, 20.0f) : Rgb{0.9f, 0.9f, 0.88f};
        if (in_leaf) {
          float lu = (u - f.u0) / (f.u1 - f.u0), lz = z / f.z1;
          bool panel_edge = (std::abs(lu - 0.15f) < 0.01f || std::abs(lu - 0.85f) < 0.01f) &&
                            ((lz > 0.08f && lz < 0.45f) || (lz > 0.55f && lz < 0.92f));
          bool panel_edge_h = (lu > 0.15f && lu < 0.85f) &&
                              (std::abs(lz - 0.08f) < 0.005f || std::abs(lz - 0.45f) < 0.005f ||
                               std::abs(lz - 0.55f) < 0.005f || std::abs(lz - 0.92f) < 0.005f);
          if (panel_edge || panel_edge_h) c = Scale(c, 0.6f);
          float hx = u - (f.u0 + 0.88f * (f.u1 - f.u0)), hz = z - 1.0f;
          if (std::abs(hz) < 0.012f && hx > -0.1f && hx < 0.0f) c = {0.8f, 0.78f, 0.7f};
        } else {
          c = Scale(c, 0.85f + 0.1f * Fbm(u * 40, z * 40, 2, s + 6u));
        }
        Put(t, x, y, c);
      });
    } else {
      ForRect(t, f.u0 - 0.05f, f.u1 + 0.05f, f.z0 - 0.05f, f.z1 + 0.05f, true, [&](int x, int y, float u, float z) {
        bool glass = u >= f.u0 && u < f.u1 && z >= f.z0 && z < f.z1;
        float mid_u = 0.5f * (f.u0 + f.u1), mid_z = 0.5f * (f.z0 + f.z1);
        if (glass && (std::abs(u - mid_u) < 0.025f || std::abs(z - mid_z) < 0.025f)) glass = false;
        if (!glass) {
          Put(t, x, y, Rgb{0.93f, 0.93f, 0.92f});
          return;
        }
        // The view outside: sky with clouds over a line of trees and buildings.
        float lz = (z - f.z0) / (f.z1 - f.z0);
        float skyline = 0.25f + 0.25f * Fbm(u * 2.0f, 0.0f, 4, s + 7u) +
                        (Hash01(static_cast<int>(u * 6.0f), 0, s) > 0.5f ? 0.15f : 0.0f);
        Rgb c;
        if (lz > skyline) {
          float cloud = Fbm(u * 3.0f, z * 5.0f, 5, s + 8u);
          c = Mix(Rgb{0.55f, 0.72f, 0.95f}, Rgb{0.97f, 0.97f, 0.98f}, std::clamp((cloud - 0.45f) * 3.0f, 0.0f, 1.0f));
        } else {
          float leaf = Fbm(u * 25.0f, z * 25.0f, 4, s + 9u);
          c = Mix(Rgb{0.2f, 0.35f, 0.15f}, Rgb{0.45f, 0.5f, 0.3f}, leaf);
        }
        Put(t, x, y, c, 1.0f);
      });
    }
  }
  // Posters and pictures avoiding the door, the window and each other.
  struct Rect {
    float u0, u1, z0, z1;
  };
  std::vector<Rect> taken;
  for (const WallFeature& f : features) taken.push_back({f.u0 - 0.2f, f.u1 + 0.2f, 0.0f, t.height_m});
  const int wanted = std::max(1, static_cast<int>(t.width_m / 1.6f));
  for (int attempt = 0, placed = 0; attempt < 60 && placed < wanted; ++attempt) {
    float w = static_cast<float>(rng.Uniform(0.35, 1.1)), h = static_cast<float>(rng.Uniform(0.4, 1.0));
    float cu = static_cast<float>(rng.Uniform(w / 2 + 0.1, t.width_m - w / 2 - 0.1));
    float cz = static_cast<float>(rng.Uniform(1.1, std::min(1.9, t.height_m - h / 2 - 0.15)));
    Rect r{cu - w / 2, cu + w / 2, cz - h / 2, cz + h / 2};
    if (r.u0 < 0 || r.u1 > t.width_m || r.z0 < 0.6f) continue;
    bool overlap = false;
    for (const Rect& o : taken)
      if (r.u0 < o.u1 + 0.1f && r.u1 > o.u0 - 0.1f && r.z0 < o.z1 + 0.1f && r.z1 > o.z0 - 0.1f) overlap = true;
    if (overlap) continue;
    taken.push_back(r);
    PaintPoster(t, rng, r.u0, r.u1, r.z0, r.z1);
    ++placed;
  }
  // Light switches and sockets: small high-contrast marks.
  for (int i = 0; i < 3; ++i) {
    float cu = static_cast<float>(rng.Uniform(0.2, t.width_m - 0.2));
    float cz = i == 0 ? 1.1f : 0.3f;
    ForRect(t, cu - 0.04f, cu + 0.04f, cz - 0.04f, cz + 0.04f, true, [&](int x, int y, float u, float z) {
      bool hole = std::abs(u - cu) < 0.012f && std::abs(z - cz) < 0.02f;
      Put(t, x, y, hole ? Rgb{0.3f, 0.3f, 0.3f} : Rgb{0.97f, 0.97f, 0.95f});
    });
  }
}

void PaintFloor(uint32_t seed, float ru0, float ru1, float rv0, float rv1, PaintTarget& t) {
  Rng rng(seed);
  const bool tiles = rng.Bernoulli(0.35);
  const Rgb wood = RandomWoodColor(rng);
  const Rgb tile = RandomColor(rng, 0.0f, 0.25f, 0.55f, 0.9f);
  const float plank_w = static_cast<float>(rng.Uniform(0.12, 0.2));
  const float plank_l = static_cast<float>(rng.Uniform(0.9, 1.5));
  const float tile_m = static_cast<float>(rng.Uniform(0.3, 0.6));
  const Rgb rug_a = RandomColor(rng, 0.4f, 0.8f, 0.3f, 0.7f), rug_b = RandomColor(rng, 0.3f, 0.8f, 0.5f, 0.9f);
  const uint32_t s = static_cast<uint32_t>(rng.Next());
  ForRect(t, 0, t.width_m, 0, t.height_m, false, [&](int x, int y, float u, float v) {
    Rgb c;
    if (u >= ru0 && u < ru1 && v >= rv0 && v < rv1) {
      // Rug: border bands and a diamond pattern, woolly noise.
      float du = std::min(u - ru0, ru1 - u), dv = std::min(v - rv0, rv1 - v), d = std::min(du, dv);
      float diamond = std::abs(std::fmod(u * 4.0f + 100.0f, 1.0f) - 0.5f) + std::abs(std::fmod(v * 4.0f + 100.0f, 1.0f) - 0.5f);
      c = d < 0.08f ? rug_b : d < 0.12f ? rug_a : (diamond < 0.3f ? rug_b : rug_a);
      if (d > 0.12f && std::abs(diamond - 0.3f) < 0.03f) c = Scale(c, 0.5f);
      c = Scale(c, 0.8f + 0.35f * Fbm(u * 80.0f, v * 80.0f, 2, s + 3u));
    } else if (tiles) {
      float gu = u / tile_m, gv = v / tile_m;
      int iu = static_cast<int>(std::floor(gu)), iv = static_cast<int>(std::floor(gv));
      float fu = gu - iu, fv = gv - iv;
      float grout = 0.006f / tile_m;
      if (fu < grout || fv < grout) {
        c = {0.35f, 0.33f, 0.3f};
      } else {
        float tone = 0.85f + 0.2f * Hash01(iu, iv, s);
        float vein = std::abs(std::sin(kTwoPi * (u * 1.5f + 3.0f * Fbm(u * 2.0f, v * 2.0f, 5, s + iu * 31u + iv))));
        c = Scale(tile, tone * (0.8f + 0.2f * std::pow(vein, 0.3f)));
      }
    } else {
      int row = static_cast<int>(std::floor(v / plank_w));
      float off = Hash01(row, 1, s) * plank_l;
      float pu = (u + off) / plank_l;
      int col = static_cast<int>(std::floor(pu));
      float lu = (pu - col) * plank_l, lv = v - row * plank_w;
      Rgb base = Scale(wood, 0.8f + 0.35f * Hash01(col, row, s + 1u));
      c = WoodAt(lu + col * 3.7f, lv + row * 1.3f, base, s + 2u, 30.0f);
      if (lu < 0.003f || lv < 0.003f) c = Scale(c, 0.45f);
    }
    c = Scale(c, Grain(u, v, s + 9u, 0.1f));
    Put(t, x, y, c);
  });
}

void PaintCeiling(uint32_t seed, const std::vector<std::array<float, 2>>& panels, PaintTarget& t) {
  Rng rng(seed);
  const uint32_t s = static_cast<uint32_t>(rng.Next());
  const float tile_m = 0.6f;
  ForRect(t, 0, t.width_m, 0, t.height_m, false, [&](int x, int y, float u, float v) {
    for (const auto& p : panels)
      if (std::abs(u - p[0]) < 0.3f && std::abs(v - p[1]) < 0.3f) {
        bool louvre = std::abs(u - p[0]) > 0.28f || std::abs(v - p[1]) > 0.28f ||
                      std::abs(std::fmod(u - p[0] + 10.0f, 0.1f)) < 0.01f;
        Put(t, x, y, louvre ? Rgb{0.75f, 0.75f, 0.75f} : Rgb{1.0f, 0.98f, 0.93f}, louvre ? 0.0f : 1.0f);
        return;
      }
    float fu = u / tile_m - std::floor(u / tile_m), fv = v / tile_m - std::floor(v / tile_m);
    float pores = Fbm(u * 90.0f, v * 90.0f, 2, s);
    Rgb c = Scale(Rgb{0.9f, 0.89f, 0.86f}, 0.85f + 0.2f * pores + 0.05f * Fbm(u, v, 3, s + 1u));
    if (fu < 0.015f || fv < 0.015f) c = {0.6f, 0.6f, 0.6f};
    Put(t, x, y, c);
  });
}

std::vector<float> PaintDetail(int size, uint32_t seed) {
  std::vector<float> out(static_cast<size_t>(size) * size);
  // Tileable value noise: lattice coordinates taken modulo the period.
  auto periodic = [&](float x, float y, int period, uint32_t sd) {
    float fx = std::floor(x), fy = std::floor(y);
    int ix = static_cast<int>(fx), iy = static_cast<int>(fy);
    float tx = x - fx, ty = y - fy;
    tx = tx * tx * (3 - 2 * tx);
    ty = ty * ty * (3 - 2 * ty);
    auto h = [&](int a, int b) { return Hash01(((a % period) + period) % period, ((b % period) + period) % period, sd); };
    float a = h(ix, iy), b = h(ix + 1, iy), c = h(ix, iy + 1), d = h(ix + 1, iy + 1);
    float top = a + (b - a) * tx, bottom = c + (d - c) * tx;
    return top + (bottom - top) * ty;
  };
  for (int y = 0; y < size; ++y)
    for (int x = 0; x < size; ++x) {
      float sum = 0, norm = 0, amp = 1;
      for (int period = 8; period <= size / 2; period *= 2) {
        float cell = static_cast<float>(size) / period;
        sum += amp * periodic(x / cell, y / cell, period, seed + period);
        norm += amp;
        amp *= 0.8f;
      }
      out[static_cast<size_t>(y) * size + x] = sum / norm;
    }
  // Stretch to use the full range (sums of noise crowd around 0.5).
  float lo = 1, hi = 0;
  for (float v : out) lo = std::min(lo, v), hi = std::max(hi, v);
  for (float& v : out) v = (v - lo) / std::max(1e-6f, hi - lo);
  return out;
}

}  // namespace egonav::sim
