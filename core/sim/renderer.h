// Deterministic CPU ray caster for the synthetic room (core/sim/scene.h):
// one primary ray per pixel (or ss x ss with supersampling) against the room
// box, the furniture boxes and the fruit spheres; textures are sampled
// trilinearly from their mip chains with the level chosen from the pixel's
// footprint on the surface, so distant and grazing surfaces do not alias.
// Lighting is baked into the textures except on the fruits (Lambert + Blinn).
// Rows are split over `threads` std::threads; every pixel is computed
// independently, so the image does not depend on the thread count.
//
//   cv::Mat bgr;
//   RenderFrame(scene, camera, world_from_cam, bgr);     // CV_8UC3, camera size
#pragma once

#include <Eigen/Geometry>
#include <opencv2/core.hpp>

#include "core/geometry/camera.h"
#include "core/sim/scene.h"

namespace egonav::sim {

struct RenderOptions {
  int threads = 2;        // worker threads (>= 1)
  int supersampling = 1;  // rays per pixel along each axis (1..4): 2 = 4 rays per pixel
  void Check() const;
};

// `camera`: pinhole intrinsics without distortion (pixel (0,0) centre at the
// top-left pixel). `world_from_cam`: optical frame (x right, y down, z forward).
// `image` is (re)allocated to camera.height x camera.width, CV_8UC3 BGR.
void RenderFrame(const Scene& scene, const geometry::CameraIntrinsics& camera,
                 const Eigen::Isometry3d& world_from_cam, cv::Mat& image,
                 const RenderOptions& options = {});

// What the ray through pixel (u, v) (pixel coordinates, may be fractional) hits.
struct RayHit {
  double distance_m = 0;       // along the ray from the camera centre
  Eigen::Vector3d point = Eigen::Vector3d::Zero();
  int box = -1;                // index into scene.boxes, -1 if none
  int sphere = -1;             // index into scene.spheres, -1 if none
  int room_face = -1;          // 0..5 when the room itself was hit (4 = floor, 5 = ceiling)
};
RayHit CastPixelRay(const Scene& scene, const geometry::CameraIntrinsics& camera,
                    const Eigen::Isometry3d& world_from_cam, double u, double v);

}  // namespace egonav::sim
