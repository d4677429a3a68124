#include "core/sim/texture.h"

#include <algorithm>
#include <cmath>
#include <cstring>

#include "core/util/error.h"

namespace egonav::sim {

namespace {
inline uint32_t HashU32(uint32_t x, uint32_t y, uint32_t seed) {
  uint32_t h = seed * 0x9E3779B1u ^ x * 0x85EBCA77u ^ y * 0xC2B2AE3Du;
  h ^= h >> 15;
  h *= 0x2C1B3C6Du;
  h ^= h >> 12;
  h *= 0x297A2D39u;
  h ^= h >> 15;
  return h;
}
}  // namespace

float Hash01(int32_t x, int32_t y, uint32_t seed) {
  return (HashU32(static_cast<uint32_t>(x), static_cast<uint32_t>(y), seed) >> 8) * (1.0f / 16777216.0f);
}

float ValueNoise(float x, float y, uint32_t seed) {
  int32_t ix = FloorToInt(x), iy = FloorToInt(y);
  float tx = x - static_cast<float>(ix), ty = y - static_cast<float>(iy);
  tx = tx * tx * (3.0f - 2.0f * tx);
  ty = ty * ty * (3.0f - 2.0f * ty);
  float a = Hash01(ix, iy, seed), b = Hash01(ix + 1, iy, seed);
  float c = Hash01(ix, iy + 1, seed), d = Hash01(ix + 1, iy + 1, seed);
  return (a + (b - a) * tx) + ((c + (d - c) * tx) - (a + (b - a) * tx)) * ty;
}

float Fbm(float x, float y, int octaves, uint32_t seed, float gain) {
  float sum = 0, amp = 1, norm = 0;
  for (int i = 0; i < octaves; ++i) {
    sum += amp * ValueNoise(x, y, seed + 7919u * i);
    norm += amp;
    amp *= gain;
    // Rotate a little between octaves so lattice axes do not line up.
    float nx = 1.6f * x - 1.2f * y + 17.3f, ny = 1.2f * x + 1.6f * y - 9.1f;
    x = nx;
    y = ny;
  }
  return sum / norm;
}

namespace {
MipLevel MakeLevel(int w, int h, int channels, const std::vector<float>& data, int level0_w, int level0_h) {
  MipLevel lvl;
  lvl.width = w;
  lvl.height = h;
  lvl.scale_x = static_cast<float>(w) / level0_w;
  lvl.scale_y = static_cast<float>(h) / level0_h;
  auto byte = [](float v) { return static_cast<uint32_t>(std::clamp(v, 0.0f, 1.0f) * 255.0f + 0.5f); };
  const size_t n = static_cast<size_t>(w) * h;
  if (channels == 3) {
    lvl.packed.resize(n);
    for (size_t i = 0; i < n; ++i)
      lvl.packed[i] = byte(data[3 * i]) | (byte(data[3 * i + 1]) << 8) | (byte(data[3 * i + 2]) << 16);
  } else {
    lvl.texels.resize(n * channels);
    for (size_t i = 0; i < n * channels; ++i) lvl.texels[i] = static_cast<uint8_t>(byte(data[i]));
  }
  return lvl;
}
}  // namespace

Texture Texture::FromFloat(int width, int height, int channels, const std::vector<float>& data, bool wrap) {
  if ((channels != 1 && channels != 3) || width <= 0 || height <= 0 ||
      data.size() < static_cast<size_t>(width) * height * channels)
    throw Error("texture", "", "needs 1 or 3 channels and width * height * channels values");
  Texture tex;
  tex.channels_ = channels;
  tex.wrap_ = wrap;
  // Mips are filtered from float data so repeated rounding does not darken them.
  std::vector<float> cur(data.begin(), data.begin() + static_cast<size_t>(width) * height * channels);
  int w = width, h = height;
  tex.levels_.push_back(MakeLevel(w, h, channels, cur, width, height));
  while (w > 1 || h > 1) {
    int nw = std::max(1, w / 2), nh = std::max(1, h / 2);
    std::vector<float> next(static_cast<size_t>(nw) * nh * channels);
    for (int y = 0; y < nh; ++y)
      for (int x = 0; x < nw; ++x)
        for (int c = 0; c < channels; ++c) {
          int x0 = std::min(2 * x, w - 1), x1 = std::min(2 * x + 1, w - 1);
          int y0 = std::min(2 * y, h - 1), y1 = std::min(2 * y + 1, h - 1);
          next[(static_cast<size_t>(y) * nw + x) * channels + c] =
              0.25f * (cur[(static_cast<size_t>(y0) * w + x0) * channels + c] +
                       cur[(static_cast<size_t>(y0) * w + x1) * channels + c] +
                       cur[(static_cast<size_t>(y1) * w + x0) * channels + c] +
                       cur[(static_cast<size_t>(y1) * w + x1) * channels + c]);
        }
    tex.levels_.push_back(MakeLevel(nw, nh, channels, next, width, height));
    cur.swap(next);
    w = nw;
    h = nh;
  }
  return tex;
}

}  // namespace egonav::sim
