// Precomputed surface textures with mip levels, and the procedural noise that
// paints them. Texels are 8-bit (RGB packed in words, sampled with integer
// weights); coordinates are in level-0 texels.
//
//   Texture tex = Texture::FromFloat(w, h, 3, rgb);   // rgb: w*h*3 floats in [0, 1]
//   float c[3];
//   tex.SampleTrilinear(u, v, lod, c);                // lod = log2(texels per pixel)
#pragma once

#include <cmath>
#include <cstdint>
#include <cstring>
#include <vector>

namespace egonav::sim {

struct MipLevel {
  int width = 0, height = 0;
  float scale_x = 1, scale_y = 1;  // level-0 texel coordinates to this level's
  std::vector<uint8_t> texels;   // 1 channel: row-major bytes
  std::vector<uint32_t> packed;  // 3 channels: row-major 0x00BBGGRR words
};

// floor() as an int without a libm call (baseline x86-64 has no SSE4.1 round);
// valid for |x| < 2^31.
inline int FloorToInt(float x) {
  const int i = static_cast<int>(x);
  return i - (x < static_cast<float>(i) ? 1 : 0);
}

class Texture {
 public:
  // `channels`: 1 or 3. Builds the mip chain by 2x2 box filtering down to 1x1. `wrap`: the texture
  // tiles (coordinates wrap) instead of clamping at the border.
  static Texture FromFloat(int width, int height, int channels, const std::vector<float>& data, bool wrap = false);

  int channels() const { return channels_; }
  int width() const { return levels_.empty() ? 0 : levels_[0].width; }
  int height() const { return levels_.empty() ? 0 : levels_[0].height; }
  int num_levels() const { return static_cast<int>(levels_.size()); }
  const MipLevel& level(int i) const { return levels_[i]; }

  // Bilinear sample of level `lvl` (clamped to the chain) at level-0 texel
  // coordinates (u, v); texel centres at +0.5. Writes channels() values in [0, 1].
  void SampleBilinear(float u, float v, int lvl, float* out) const {  // 1 or 3 channels
    if (channels_ == 3) SampleBilinearT<3>(u, v, lvl, out);
    else SampleBilinearT<1>(u, v, lvl, out);
  }
  // Blend of the two levels around `lod` (log2 of level-0 texels per pixel).
  void SampleTrilinear(float u, float v, float lod, float* out) const {
    if (channels_ == 3) SampleTrilinearT<3>(u, v, lod, out);
    else SampleTrilinearT<1>(u, v, lod, out);
  }

  template <int CH>
  void SampleBilinearT(float u, float v, int lvl, float* out) const {
    const int last = static_cast<int>(levels_.size()) - 1;
    lvl = lvl < 0 ? 0 : lvl > last ? last : lvl;
    const MipLevel& L = levels_[lvl];
    const float x = u * L.scale_x - 0.5f, y = v * L.scale_y - 0.5f;
    int x0 = FloorToInt(x), y0 = FloorToInt(y);
    const float tx = x - static_cast<float>(x0), ty = y - static_cast<float>(y0);
    int x1 = x0 + 1, y1 = y0 + 1;
    if (wrap_) {  // wrapping textures have power-of-two sizes
      x0 &= L.width - 1; x1 &= L.width - 1; y0 &= L.height - 1; y1 &= L.height - 1;
    } else {
      const int wm = L.width - 1, hm = L.height - 1;
      x0 = x0 < 0 ? 0 : x0 > wm ? wm : x0;
      x1 = x1 < 0 ? 0 : x1 > wm ? wm : x1;
      y0 = y0 < 0 ? 0 : y0 > hm ? hm : y0;
      y1 = y1 < 0 ? 0 : y1 > hm ? hm : y1;
    }
    if constexpr (CH == 3) {
      // Integer bilinear weights summing to 256, applied to all three channels
      // at once in 16-bit lanes of a 64-bit word (no lane can overflow).
      const uint32_t* r0 = L.packed.data() + static_cast<size_t>(y0) * L.width;
      const uint32_t* r1 = L.packed.data() + static_cast<size_t>(y1) * L.width;
      const uint32_t ax = static_cast<uint32_t>(tx * 16.0f + 0.5f), ay = static_cast<uint32_t>(ty * 16.0f + 0.5f);
      const uint64_t w00 = (16 - ax) * (16 - ay), w10 = ax * (16 - ay), w01 = (16 - ax) * ay, w11 = ax * ay;
      auto spread = [](uint32_t c) {
        return static_cast<uint64_t>(c & 0xFFu) | (static_cast<uint64_t>(c & 0xFF00u) << 8) |
               (static_cast<uint64_t>(c & 0xFF0000u) << 16);
      };
      const uint64_t acc = spread(r0[x0]) * w00 + spread(r0[x1]) * w10 + spread(r1[x0]) * w01 + spread(r1[x1]) * w11;
      const float k = 1.0f / (255.0f * 256.0f);
      out[0] = static_cast<float>(acc & 0xFFFFu) * k;
      out[1] = static_cast<float>((acc >> 16) & 0xFFFFu) * k;
      out[2] = static_cast<float>((acc >> 32) & 0xFFFFu) * k;
    } else {
      const uint8_t* r0 = L.texels.data() + static_cast<size_t>(y0) * L.width;
      const uint8_t* r1 = L.texels.data() + static_cast<size_t>(y1) * L.width;
      const uint32_t ax = static_cast<uint32_t>(tx * 16.0f + 0.5f), ay = static_cast<uint32_t>(ty * 16.0f + 0.5f);
      const uint32_t acc = r0[x0] * ((16 - ax) * (16 - ay)) + r0[x1] * (ax * (16 - ay)) + r1[x0] * ((16 - ax) * ay) +
                           r1[x1] * (ax * ay);
      out[0] = static_cast<float>(acc) * (1.0f / (255.0f * 256.0f));
    }
  }

  template <int CH>
  void SampleTrilinearT(float u, float v, float lod, float* out) const {
    const int last = static_cast<int>(levels_.size()) - 1;
    if (lod <= 0.0f) return SampleBilinearT<CH>(u, v, 0, out);
    if (lod >= static_cast<float>(last)) return SampleBilinearT<CH>(u, v, last, out);
    const int l0 = static_cast<int>(lod);
    const float f = lod - static_cast<float>(l0);
    float a[CH], b[CH];
    SampleBilinearT<CH>(u, v, l0, a);
    SampleBilinearT<CH>(u, v, l0 + 1, b);
    for (int c = 0; c < CH; ++c) out[c] = a[c] + (b[c] - a[c]) * f;
  }

  // Texels per metre on the surface it covers (set by the scene builder).
  float texels_per_m = 1.0f;

 private:
  std::vector<MipLevel> levels_;
  int channels_ = 3;
  bool wrap_ = false;
};

// Deterministic value noise in [0, 1] on an integer lattice (period 2^32),
// smoothly interpolated; `seed` selects an independent field.
float ValueNoise(float x, float y, uint32_t seed);
// Fractal sum of `octaves` value-noise octaves, each at twice the frequency and
// `gain` times the amplitude of the previous; normalised to [0, 1].
float Fbm(float x, float y, int octaves, uint32_t seed, float gain = 0.5f);
// A hash of integer coordinates to [0, 1).
float Hash01(int32_t x, int32_t y, uint32_t seed);

// Fast log2 (error < 0.01), for mip level selection.
inline float FastLog2(float x) {
  uint32_t bits;
  std::memcpy(&bits, &x, sizeof(bits));
  const float exponent = static_cast<float>(static_cast<int>((bits >> 23) & 255) - 128);
  bits = (bits & 0x007FFFFFu) | 0x3F800000u;  // mantissa in [1, 2)
  float m;
  std::memcpy(&m, &bits, sizeof(m));
  // Quadratic fit of 1 + log2(m) on [1, 2).
  return exponent + (-0.34484843f * m + 2.02466578f) * m - 0.67487759f;
}

}  // namespace egonav::sim
