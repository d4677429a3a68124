#include "core/sim/renderer.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <thread>

#include "core/util/error.h"

namespace egonav::sim {

namespace {

constexpr float kInf = std::numeric_limits<float>::infinity();
constexpr int kTileW = 32, kTileH = 8;
constexpr int kMaxCandidates = 256;

struct V3 {
  float x, y, z;
  float operator[](int i) const { return i == 0 ? x : i == 1 ? y : z; }
};

struct Hit {
  float t = kInf;
  int box = -1;     // -1: room or sphere
  int sphere = -1;
  int face = 0;     // box or room face
};

// Per-frame screen rectangles of boxes (indices < n_boxes) and spheres.
struct Candidates {
  int count = 0;
  int ids[kMaxCandidates];
};

struct FrameContext {
  const Scene* scene;
  float fx, fy, cx, cy;
  float R[9];  // world_from_cam rotation, row-major
  V3 origin;
  int width, height, ss;
  std::vector<std::array<int, 4>> rects;  // x0, y0, x1, y1 per primitive (boxes then spheres), inclusive
};

inline float SafeInv(float d) { return 1.0f / (std::abs(d) < 1e-12f ? (d < 0 ? -1e-12f : 1e-12f) : d); }

inline void Intersect(const FrameContext& f, const V3& d, const int* ids, int n, Hit& hit) {
  const Scene& s = *f.scene;
  const V3& o = f.origin;
  const float ix = SafeInv(d.x), iy = SafeInv(d.y), iz = SafeInv(d.z);
  // Room interior: the nearest wall in the direction of travel.
  {
    const Box& r = s.room;
    float tx = ((ix >= 0 ? r.max[0] : r.min[0]) - o.x) * ix;
    float ty = ((iy >= 0 ? r.max[1] : r.min[1]) - o.y) * iy;
    float tz = ((iz >= 0 ? r.max[2] : r.min[2]) - o.z) * iz;
    if (tx <= ty && tx <= tz) { hit.t = tx; hit.face = ix >= 0 ? 1 : 0; }
    else if (ty <= tz) { hit.t = ty; hit.face = iy >= 0 ? 3 : 2; }
    else { hit.t = tz; hit.face = iz >= 0 ? 5 : 4; }
    hit.box = -1;
    hit.sphere = -1;
  }
  const int n_boxes = static_cast<int>(s.boxes.size());
  for (int k = 0; k < n; ++k) {
    const int id = ids[k];
    if (id < n_boxes) {
      const Box& b = s.boxes[id];
      float t1x = (b.min[0] - o.x) * ix, t2x = (b.max[0] - o.x) * ix;
      float t1y = (b.min[1] - o.y) * iy, t2y = (b.max[1] - o.y) * iy;
      float t1z = (b.min[2] - o.z) * iz, t2z = (b.max[2] - o.z) * iz;
      float nx = std::min(t1x, t2x), ny = std::min(t1y, t2y), nz = std::min(t1z, t2z);
      float tn = std::max(nx, std::max(ny, nz));
      float tf = std::min(std::max(t1x, t2x), std::min(std::max(t1y, t2y), std::max(t1z, t2z)));
      if (tn <= tf && tn > 1e-4f && tn < hit.t) {
        hit.t = tn;
        hit.box = id;
        hit.sphere = -1;
        // Entry face: the slab entered last; a ray going +axis enters through min.
        if (tn == nx) hit.face = ix >= 0 ? 0 : 1;
        else if (tn == ny) hit.face = iy >= 0 ? 2 : 3;
        else hit.face = iz >= 0 ? 4 : 5;
      }
    } else {
      const Sphere& sp = s.spheres[id - n_boxes];
      float ox = o.x - sp.centre[0], oy = o.y - sp.centre[1], oz = o.z - sp.centre[2];
      float a = d.x * d.x + d.y * d.y + d.z * d.z;
      float b = ox * d.x + oy * d.y + oz * d.z;
      float c = ox * ox + oy * oy + oz * oz - sp.radius * sp.radius;
      float disc = b * b - a * c;
      if (disc < 0) continue;
      float t = (-b - std::sqrt(disc)) / a;
      if (t > 1e-4f && t < hit.t) {
        hit.t = t;
        hit.box = -1;
        hit.sphere = id - n_boxes;
      }
    }
  }
}

inline void ShadeFace(const FrameContext& f, const FaceMap& m, const V3& d, float t, float* rgb) {
  const Scene& s = *f.scene;
  const V3& o = f.origin;
  const float p[3] = {o.x + t * d.x, o.y + t * d.y, o.z + t * d.z};
  // Texels per pixel: the footprint across the ray (t / fx per unit of
  // camera z) stretched by the slant 1 / cos (cos clamped at 0.1), as
  // lod = 0.5 log2((t d / fx)^2 / cos^2) with cos^2 = dn^2 / |d|^2.
  const float dn = d[3 - m.u_axis - m.v_axis];  // along the face normal
  const float dlen2 = d.x * d.x + d.y * d.y + d.z * d.z;
  const float slant2 = std::min(dlen2 / (dn * dn + 1e-20f), 100.0f);
  const float k = t * m.texels_per_m / (f.fx * static_cast<float>(f.ss));
  const float lod = 0.5f * FastLog2(k * k * slant2) - 0.25f;
  const float u = (p[m.u_axis] - m.u_origin) * m.texels_per_m;
  const float v = (m.v_flip ? m.v_origin - p[m.v_axis] : p[m.v_axis] - m.v_origin) * m.texels_per_m;
  s.textures[m.texture].SampleTrilinearT<3>(u, v, lod, rgb);
  // Shared detail texture, in its own texel scale, where the surface texture
  // is magnified (lod < 0) and so lacks detail of its own; faded out over
  // half a level so that no boundary is visible.
  const float dd = s.detail_texels_per_m;
  const float lod_d = lod + m.detail_lod_offset;
  const float fade = std::min(1.0f, 2.0f * (m.detail_lod_offset - lod_d + 0.5f));
  if (fade > 0.0f) {
    float g;
    const float du = (p[m.u_axis] - m.u_origin) * dd + m.detail_offset_u;
    const float dv = (p[m.v_axis] - m.v_origin) * dd + m.detail_offset_v;
    s.detail.SampleBilinearT<1>(du, dv, static_cast<int>(lod_d + 0.5f), &g);
    const float gain = 1.0f + fade * s.detail_strength * (g - 0.5f);
    rgb[0] *= gain;
    rgb[1] *= gain;
    rgb[2] *= gain;
  }
}

inline void ShadeSphere(const FrameContext& f, const Sphere& sp, const V3& d, float t, float* rgb) {
  const Scene& s = *f.scene;
  const V3& o = f.origin;
  const float p[3] = {o.x + t * d.x, o.y + t * d.y, o.z + t * d.z};
  float n[3] = {(p[0] - sp.centre[0]) / sp.radius, (p[1] - sp.centre[1]) / sp.radius, (p[2] - sp.centre[2]) / sp.radius};
  const float dlen = std::sqrt(d.x * d.x + d.y * d.y + d.z * d.z);
  const float lon = std::atan2(n[1], n[0]) + 3.14159265f;
  const float colat = std::acos(std::clamp(n[2], -1.0f, 1.0f));
  const Texture& tex = s.textures[sp.texture];
  const float texels_per_rad = tex.width() / 6.2831853f;
  const float footprint_m = t / (f.fx * static_cast<float>(f.ss));
  const float lod = FastLog2(std::max(footprint_m / sp.radius * texels_per_rad, 1e-6f));
  float albedo[3];
  tex.SampleTrilinear(lon * texels_per_rad, colat * texels_per_rad, lod, albedo);
  float diffuse = s.ambient, spec = 0;
  const float vx = -d.x / dlen, vy = -d.y / dlen, vz = -d.z / dlen;
  for (const PointLight& l : s.lights) {
    float lx = l.position[0] - p[0], ly = l.position[1] - p[1], lz = l.position[2] - p[2];
    float d2 = lx * lx + ly * ly + lz * lz, inv = 1.0f / std::sqrt(d2);
    lx *= inv; ly *= inv; lz *= inv;
    float ndl = n[0] * lx + n[1] * ly + n[2] * lz;
    if (ndl <= 0) continue;
    float falloff = l.intensity / (1.0f + d2 / 9.0f);
    diffuse += ndl * falloff * 1.3f;
    float hx = lx + vx, hy = ly + vy, hz = lz + vz;
    float hn = 1.0f / std::sqrt(hx * hx + hy * hy + hz * hz);
    float ndh = std::max(0.0f, (n[0] * hx + n[1] * hy + n[2] * hz) * hn);
    float p8 = ndh * ndh; p8 *= p8; p8 *= p8;
    spec += sp.specular * falloff * p8 * p8 * p8;  // ndh^48
  }
  for (int c = 0; c < 3; ++c) rgb[c] = albedo[c] * diffuse + spec;
}

inline void Shade(const FrameContext& f, const V3& d, const Hit& hit, float* rgb) {
  const Scene& s = *f.scene;
  if (hit.sphere >= 0) return ShadeSphere(f, s.spheres[hit.sphere], d, hit.t, rgb);
  const Box& b = hit.box >= 0 ? s.boxes[hit.box] : s.room;
  ShadeFace(f, s.face_maps[b.face_map[hit.face]], d, hit.t, rgb);
}

template <int SS>
void RenderRows(const FrameContext& f, const std::vector<Candidates>& tiles, int y0, int y1, cv::Mat& image) {
  const float inv_fx = 1.0f / f.fx, inv_fy = 1.0f / f.fy;
  const float* R = f.R;
  constexpr float kInvSamples = 1.0f / static_cast<float>(SS * SS);
  for (int y = y0; y < y1; ++y) {
    uint8_t* row = image.ptr<uint8_t>(y);
    for (int x = 0; x < f.width; ++x) {
      const Candidates& c = tiles[x / kTileW];
      float acc[3] = {0, 0, 0};
      for (int sy = 0; sy < SS; ++sy)
        for (int sx = 0; sx < SS; ++sx) {
          const float px = static_cast<float>(x) + (sx + 0.5f) / SS - 0.5f;
          const float py = static_cast<float>(y) + (sy + 0.5f) / SS - 0.5f;
          const float a = (px - f.cx) * inv_fx, b = (py - f.cy) * inv_fy;
          const V3 d{R[0] * a + R[1] * b + R[2], R[3] * a + R[4] * b + R[5], R[6] * a + R[7] * b + R[8]};
          Hit hit;
          Intersect(f, d, c.ids, c.count, hit);
          float rgb[3];
          Shade(f, d, hit, rgb);
          acc[0] += rgb[0];
          acc[1] += rgb[1];
          acc[2] += rgb[2];
        }
      for (int k = 0; k < 3; ++k) {
        float v = acc[2 - k] * kInvSamples * 255.0f + 0.5f;  // BGR
        row[3 * x + k] = static_cast<uint8_t>(v < 0 ? 0 : v > 255 ? 255 : v);
      }
    }
  }
}

void RenderBand(const FrameContext& f, int y0, int y1, cv::Mat& image) {
  const int n_prims = static_cast<int>(f.rects.size());
  const int tiles_x = (f.width + kTileW - 1) / kTileW;
  std::vector<Candidates> tiles(tiles_x);
  for (int tx = 0; tx < tiles_x; ++tx) {
    const int x0 = tx * kTileW, x1 = std::min(f.width, x0 + kTileW) - 1;
    Candidates& c = tiles[tx];
    c.count = 0;
    for (int i = 0; i < n_prims && c.count < kMaxCandidates; ++i) {
      const auto& r = f.rects[i];
      if (r[0] <= x1 && r[2] >= x0 && r[1] <= y1 - 1 && r[3] >= y0) c.ids[c.count++] = i;
    }
  }
  switch (f.ss) {
    case 1: return RenderRows<1>(f, tiles, y0, y1, image);
    case 2: return RenderRows<2>(f, tiles, y0, y1, image);
    case 3: return RenderRows<3>(f, tiles, y0, y1, image);
    default: return RenderRows<4>(f, tiles, y0, y1, image);
  }
}

// Conservative pixel rectangle of the part of an axis-aligned box in front of
// the near plane: the projections of the corners in front and of the points
// where box edges cross the near plane.
std::array<int, 4> ScreenRect(const FrameContext& f, const Eigen::Isometry3f& cam_from_world, const float* lo,
                              const float* hi) {
  constexpr float kNear = 0.02f;
  float x0 = kInf, y0 = kInf, x1 = -kInf, y1 = -kInf;
  Eigen::Vector3f q[8];
  for (int i = 0; i < 8; ++i)
    q[i] = cam_from_world * Eigen::Vector3f(i & 1 ? hi[0] : lo[0], i & 2 ? hi[1] : lo[1], i & 4 ? hi[2] : lo[2]);
  auto add = [&](const Eigen::Vector3f& p) {
    float u = f.fx * p.x() / p.z() + f.cx, v = f.fy * p.y() / p.z() + f.cy;
    x0 = std::min(x0, u); x1 = std::max(x1, u); y0 = std::min(y0, v); y1 = std::max(y1, v);
  };
  int in_front = 0;
  for (int i = 0; i < 8; ++i)
    if (q[i].z() >= kNear) {
      add(q[i]);
      ++in_front;
    }
  if (in_front == 0) return {1, 1, 0, 0};  // empty
  if (in_front < 8)
    for (int i = 0; i < 8; ++i)
      for (int bit : {1, 2, 4}) {
        int j = i | bit;
        if (j == i) continue;
        float zi = q[i].z(), zj = q[j].z();
        if ((zi >= kNear) == (zj >= kNear)) continue;
        float s = (kNear - zi) / (zj - zi);
        add(q[i] + s * (q[j] - q[i]));
      }
  auto clampi = [](float v, int lo_i, int hi_i) {
    return static_cast<int>(std::clamp(v, static_cast<float>(lo_i), static_cast<float>(hi_i)));
  };
  return {clampi(std::floor(x0) - 2, -1, f.width), clampi(std::floor(y0) - 2, -1, f.height),
          clampi(std::ceil(x1) + 2, -1, f.width), clampi(std::ceil(y1) + 2, -1, f.height)};
}

FrameContext MakeContext(const Scene& scene, const geometry::CameraIntrinsics& camera,
                         const Eigen::Isometry3d& world_from_cam, int ss) {
  if (!camera.distortion.empty())
    for (double k : camera.distortion)
      if (k != 0) throw Error("render", "camera", "the simulator renders pinhole images: distortion must be zero");
  camera.Check("camera");
  FrameContext f;
  f.scene = &scene;
  f.fx = static_cast<float>(camera.fx);
  f.fy = static_cast<float>(camera.fy);
  f.cx = static_cast<float>(camera.cx);
  f.cy = static_cast<float>(camera.cy);
  f.width = camera.width;
  f.height = camera.height;
  f.ss = ss;
  const Eigen::Matrix3d R = world_from_cam.rotation();
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) f.R[3 * r + c] = static_cast<float>(R(r, c));
  const Eigen::Vector3d t = world_from_cam.translation();
  f.origin = {static_cast<float>(t.x()), static_cast<float>(t.y()), static_cast<float>(t.z())};
  const Eigen::Isometry3f cam_from_world = world_from_cam.inverse().cast<float>();
  for (const Box& b : scene.boxes) f.rects.push_back(ScreenRect(f, cam_from_world, b.min.data(), b.max.data()));
  for (const Sphere& s : scene.spheres) {
    float lo[3] = {s.centre[0] - s.radius, s.centre[1] - s.radius, s.centre[2] - s.radius};
    float hi[3] = {s.centre[0] + s.radius, s.centre[1] + s.radius, s.centre[2] + s.radius};
    f.rects.push_back(ScreenRect(f, cam_from_world, lo, hi));
  }
  return f;
}

}  // namespace

void RenderOptions::Check() const {
  if (threads < 1 || threads > 256) throw Error("render options", "threads", "must be between 1 and 256");
  if (supersampling < 1 || supersampling > 4)
    throw Error("render options", "supersampling", "must be between 1 and 4 rays per pixel side");
}

void RenderFrame(const Scene& scene, const geometry::CameraIntrinsics& camera, const Eigen::Isometry3d& world_from_cam,
                 cv::Mat& image, const RenderOptions& options) {
  options.Check();
  const FrameContext f = MakeContext(scene, camera, world_from_cam, options.supersampling);
  image.create(camera.height, camera.width, CV_8UC3);
  const int bands = (camera.height + kTileH - 1) / kTileH;
  const int n_threads = std::min(options.threads, bands);
  auto work = [&](int tid) {
    for (int b = tid; b < bands; b += n_threads) RenderBand(f, b * kTileH, std::min(camera.height, (b + 1) * kTileH), image);
  };
  if (n_threads == 1) {
    work(0);
    return;
  }
  std::vector<std::thread> pool;
  for (int i = 1; i < n_threads; ++i) pool.emplace_back(work, i);
  work(0);
  for (std::thread& th : pool) th.join();
}

RayHit CastPixelRay(const Scene& scene, const geometry::CameraIntrinsics& camera, const Eigen::Isometry3d& world_from_cam,
                    double u, double v) {
  const FrameContext f = MakeContext(scene, camera, world_from_cam, 1);
  const Eigen::Vector3d dc((u - camera.cx) / camera.fx, (v - camera.cy) / camera.fy, 1.0);
  const Eigen::Vector3d dw = world_from_cam.rotation() * dc;
  const V3 d{static_cast<float>(dw.x()), static_cast<float>(dw.y()), static_cast<float>(dw.z())};
  std::vector<int> all(f.rects.size());
  for (size_t i = 0; i < all.size(); ++i) all[i] = static_cast<int>(i);
  Hit hit;
  Intersect(f, d, all.data(), static_cast<int>(all.size()), hit);
  RayHit out;
  out.distance_m = hit.t * dw.norm();
  out.point = world_from_cam.translation() + hit.t * dw;
  out.box = hit.box;
  out.sphere = hit.sphere;
  if (hit.box < 0 && hit.sphere < 0) out.room_face = hit.face;
  return out;
}

}  // namespace egonav::sim
