// The synthetic indoor room: an axis-aligned room (floor, four walls,
// ceiling) with furniture made of axis-aligned boxes, and three fruits
// (spheres) on low tables near the walls: the goal spots of SPEC §6. All
// surfaces carry precomputed textures (wood grain, tiles, posters, books,
// fabric, noise) with the lighting baked in, so rendering is a texture lookup.
//
// World frame: z up, floor at z = 0 (as the walker's). The room is sized to
// contain a given path with `room_margin_m` of free floor on every side, and
// no furniture comes within `path_clearance_m` of the path.
//
//   SceneOptions options;                       // texture_seed, texels_per_m ...
//   Scene scene = BuildRoomScene(path_points, options);
//   scene.goals[0].fruit                        // "red_apple", centre in metres
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "core/sim/texture.h"

namespace egonav::sim {

struct SceneOptions {
  uint64_t texture_seed = 1;     // furniture layout, colours and textures
  double texels_per_m = 200.0;   // texture resolution on surfaces, texels per metre
  int max_texture_size = 4096;   // texels per side; larger surfaces get coarser texels
  double room_margin_m = 1.5;    // free floor between the path's bounding box and each wall (>= 1)
  double min_room_size_m = 5.0;  // smallest room side, metres
  double room_height_m = 2.7;    // floor to ceiling, metres (raised if the path needs it)
  double path_clearance_m = 0.45;  // no furniture closer than this to the path (horizontal), metres
  bool red_apple = true;         // fruits present on their goal spots
  bool green_apple = true;
  bool orange = true;
  double fruit_radius_m = 0.04;  // radius of each fruit sphere

  void Check() const;  // throws Error naming the field
};

nlohmann::json ToJson(const SceneOptions& options);
SceneOptions SceneOptionsFromJson(const nlohmann::json& j, const std::string& where);

// Axis-aligned box. Faces are indexed 2 * axis + (positive side ? 1 : 0):
// 0 = -x, 1 = +x, 2 = -y, 3 = +y, 4 = -z (bottom), 5 = +z (top).
struct Box {
  std::array<float, 3> min{}, max{};
  std::array<int, 6> face_map{};  // index into Scene::face_maps per face
  std::string kind;               // "wall_room", "table", "shelf", ... for descriptions
};

struct Sphere {
  std::array<float, 3> centre{};
  float radius = 0.04f;
  int texture = 0;         // lat-long texture: u = longitude, v = colatitude
  float specular = 0.3f;   // Blinn-Phong highlight strength
  std::string name;        // "red_apple", "green_apple", "orange"
};

// How a face's texture is laid on it: u = (p[u_axis] - u_origin) * texels_per_m,
// v likewise (or mirrored when v_flip: row 0 at the top of a vertical face).
struct FaceMap {
  int texture = 0;
  int u_axis = 0, v_axis = 1;
  float u_origin = 0, v_origin = 0;
  bool v_flip = false;
  float texels_per_m = 1;
  float detail_offset_u = 0, detail_offset_v = 0;  // decorrelates the shared detail texture
  float detail_lod_offset = 0;  // log2(detail texels per metre / texels_per_m)
};

struct PointLight {
  std::array<float, 3> position{};
  float intensity = 1;  // scale of n.l / (1 + d^2 / 9 m^2)
};

struct GoalSpot {
  std::string name;   // "G_A", "G_B", "G_C"
  std::string fruit;  // "red_apple", "green_apple", "orange"
  Eigen::Vector3d fruit_centre_m = Eigen::Vector3d::Zero();  // where the fruit (would) sit
  bool present = true;
};

struct Scene {
  Box room;  // the room interior; faces looked at from inside
  std::vector<Box> boxes;
  std::vector<Sphere> spheres;
  std::vector<FaceMap> face_maps;
  std::vector<Texture> textures;
  Texture detail;                  // shared high-frequency grey detail (wraps), multiplies the albedo
  float detail_texels_per_m = 1024;
  float detail_strength = 0.35f;   // detail multiplies colours by 1 + strength * (d - 0.5)
  std::vector<PointLight> lights;
  float ambient = 0.35f;
  std::vector<GoalSpot> goals;

  // Room size, furniture and goal spots, for walk.json.
  nlohmann::json Describe() const;
};

// `path_points`: every position the camera and the body take (world frame,
// metres; z of body points 0). The room contains their horizontal bounding
// box with the margin, and its ceiling clears the highest point by 0.5 m.
// Textures are painted on `threads` threads (the result does not depend on it).
Scene BuildRoomScene(const std::vector<Eigen::Vector3d>& path_points, const SceneOptions& options, int threads = 2);

}  // namespace egonav::sim
