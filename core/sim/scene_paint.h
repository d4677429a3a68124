// Procedural painters for the room's surfaces (internal to core/sim). Each
// fills an albedo image (RGB in [0, 1]) and an emission mask (1 = the texel
// is a light source or a window and is not shaded) for one face, given the
// face's size in metres; the scene builder then bakes lighting into it.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "core/sim/rng.h"

namespace egonav::sim {

enum class Material {
  kWall,      // painted wall with posters, door, window, skirting board
  kFloor,     // wooden planks or tiles, with a rug
  kCeiling,   // ceiling tiles with light panels
  kWood,      // furniture wood (grain along u)
  kFabric,    // sofa upholstery
  kBooks,     // bookshelf front: shelves full of books
  kPainted,   // painted furniture side
  kDrawers,   // painted front with drawers and knobs
  kDark,      // dark stained wood / metal (legs)
  kRedApple,  // fruit lat-long textures
  kGreenApple,
  kOrange,
};

// Things on a wall that posters must avoid, in wall coordinates (metres along
// the wall's u axis, metres above the floor).
struct WallFeature {
  enum Kind { kDoor, kWindow } kind;
  float u0, u1, z0, z1;
};

struct PaintTarget {
  int width = 0, height = 0;  // texels
  float width_m = 0, height_m = 0;  // extent along u and v, metres
  // Texel (x, y) covers u_m = (x + 0.5) / width * width_m, same for v.
  std::vector<float> albedo;    // width * height * 3
  std::vector<float> emission;  // width * height
  void Resize(int w, int h, float w_m, float h_m);
};

// `v_is_height`: for vertical faces v runs downwards from the top (row 0 at
// height_m above the face's bottom).
void PaintSurface(Material material, uint32_t seed, bool v_is_height, PaintTarget& target);
// Walls: posters avoid `features`, which are drawn too.
void PaintWall(uint32_t seed, const std::vector<WallFeature>& features, PaintTarget& target);
// Floors: a rug covers [rug_u0, rug_u1] x [rug_v0, rug_v1] (metres; none if empty).
void PaintFloor(uint32_t seed, float rug_u0, float rug_u1, float rug_v0, float rug_v1, PaintTarget& target);
// Ceilings: emissive light panels centred at the given (u, v) metres.
void PaintCeiling(uint32_t seed, const std::vector<std::array<float, 2>>& panels, PaintTarget& target);

// Tileable grey detail noise, size x size texels (power of two).
std::vector<float> PaintDetail(int size, uint32_t seed);

}  // namespace egonav::sim
