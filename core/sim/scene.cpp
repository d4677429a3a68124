#include "core/sim/scene.h"

#include <algorithm>
#include <cmath>
#include <atomic>
#include <limits>
#include <optional>
#include <thread>

#include "core/sim/rng.h"
#include "core/sim/scene_paint.h"
#include "core/util/error.h"
#include "core/util/json_io.h"

namespace egonav::sim {

namespace {

constexpr float kDetailTexelsPerM = 1024.0f;  // period 0.25 m of the 256-texel detail tile

// Item boxes before texturing: materials per face (index as Box faces).
struct DraftBox {
  Box box;
  std::array<Material, 6> material{};
};

struct Rect2 {
  float x0, x1, y0, y1;
};

float DistToRect(float x, float y, const Rect2& r) {
  float dx = std::max({r.x0 - x, 0.0f, x - r.x1});
  float dy = std::max({r.y0 - y, 0.0f, y - r.y1});
  return std::sqrt(dx * dx + dy * dy);
}

// A wall's frame: u runs along the wall, d into the room. Walls: 0 at y = y0,
// 1 at x = x1, 2 at y = y1, 3 at x = x0, counter-clockwise seen from above.
struct WallFrame {
  float ox, oy;  // wall start (u = 0) on the floor
  float ux, uy;  // unit along the wall
  float dx, dy;  // unit into the room
  float length;
};

WallFrame WallOf(int wall, const Box& room) {
  const float x0 = room.min[0], x1 = room.max[0], y0 = room.min[1], y1 = room.max[1];
  switch (wall) {
    case 0: return {x0, y0, 1, 0, 0, 1, x1 - x0};
    case 1: return {x1, y0, 0, 1, -1, 0, y1 - y0};
    case 2: return {x1, y1, -1, 0, 0, -1, x1 - x0};
    default: return {x0, y1, 0, -1, 1, 0, y1 - y0};
  }
}

// An axis-aligned box from wall-local extents (u along the wall, d from the wall).
Box WallBox(const WallFrame& w, float u0, float u1, float d0, float d1, float z0, float z1) {
  float ax = w.ox + w.ux * u0 + w.dx * d0, ay = w.oy + w.uy * u0 + w.dy * d0;
  float bx = w.ox + w.ux * u1 + w.dx * d1, by = w.oy + w.uy * u1 + w.dy * d1;
  Box b;
  b.min = {std::min(ax, bx), std::min(ay, by), z0};
  b.max = {std::max(ax, bx), std::max(ay, by), z1};
  return b;
}

// Face of a box whose outward normal points along (dx, dy) (into the room for wall items).
int FaceTowards(float dx, float dy) {
  if (dx > 0.5f) return 1;
  if (dx < -0.5f) return 0;
  if (dy > 0.5f) return 3;
  return 2;
}

DraftBox MakeDraft(const Box& b, Material sides, Material top, int front_face = -1, Material front = Material::kWood) {
  DraftBox d;
  d.box = b;
  d.material.fill(sides);
  d.material[5] = top;
  d.material[4] = Material::kDark;
  if (front_face >= 0) d.material[front_face] = front;
  return d;
}

struct Item {
  std::vector<DraftBox> boxes;
  Rect2 footprint;
  std::string kind;
};

Rect2 FootprintOf(const std::vector<DraftBox>& boxes) {
  Rect2 r{std::numeric_limits<float>::max(), -std::numeric_limits<float>::max(),
          std::numeric_limits<float>::max(), -std::numeric_limits<float>::max()};
  for (const DraftBox& d : boxes) {
    r.x0 = std::min(r.x0, d.box.min[0]);
    r.x1 = std::max(r.x1, d.box.max[0]);
    r.y0 = std::min(r.y0, d.box.min[1]);
    r.y1 = std::max(r.y1, d.box.max[1]);
  }
  return r;
}

// Furniture against a wall, `width` along it starting at u0.
Item MakeWallItem(const std::string& kind, const WallFrame& w, float u0, float width, Rng& rng) {
  Item item;
  item.kind = kind;
  const int front = FaceTowards(w.dx, w.dy);
  auto add = [&](float a0, float a1, float d0, float d1, float z0, float z1, Material sides, Material top,
                 Material front_mat) {
    item.boxes.push_back(MakeDraft(WallBox(w, u0 + a0, u0 + a1, d0, d1, z0, z1), sides, top, front, front_mat));
  };
  if (kind == "shelf") {
    float h = static_cast<float>(rng.Uniform(1.5, 2.0));
    add(0, width, 0.0f, 0.32f, 0, h, Material::kWood, Material::kWood, Material::kBooks);
  } else if (kind == "sofa") {
    add(0.18f, width - 0.18f, 0.0f, 0.85f, 0, 0.42f, Material::kFabric, Material::kFabric, Material::kFabric);
    add(0.18f, width - 0.18f, 0.0f, 0.22f, 0.42f, 0.85f, Material::kFabric, Material::kFabric, Material::kFabric);
    add(0, 0.18f, 0.0f, 0.85f, 0, 0.62f, Material::kFabric, Material::kFabric, Material::kFabric);
    add(width - 0.18f, width, 0.0f, 0.85f, 0, 0.62f, Material::kFabric, Material::kFabric, Material::kFabric);
  } else if (kind == "dresser") {
    float h = static_cast<float>(rng.Uniform(0.7, 1.0));
    add(0, width, 0.0f, 0.45f, 0, h, Material::kPainted, Material::kWood, Material::kDrawers);
  } else if (kind == "desk") {
    add(0, width, 0.0f, 0.7f, 0.72f, 0.76f, Material::kWood, Material::kWood, Material::kWood);
    for (float a : {0.03f, width - 0.07f})
      for (float d : {0.03f, 0.63f}) add(a, a + 0.04f, d, d + 0.04f, 0, 0.72f, Material::kDark, Material::kDark, Material::kDark);
    add(0.05f, 0.5f, 0.05f, 0.6f, 0, 0.6f, Material::kPainted, Material::kWood, Material::kDrawers);
  } else {  // "goal_table": a low side table the fruit sits on
    add(0, width, 0.0f, width, 0.0f, 0.41f, Material::kPainted, Material::kWood, Material::kDrawers);
    add(-0.02f, width + 0.02f, 0.0f, width + 0.02f, 0.41f, 0.45f, Material::kWood, Material::kWood, Material::kWood);
  }
  item.footprint = FootprintOf(item.boxes);
  return item;
}

Item MakeFreeTable(float cx, float cy, float lx, float ly) {
  Item item;
  item.kind = "table";
  auto add = [&](float x0, float x1, float y0, float y1, float z0, float z1, Material m) {
    Box b;
    b.min = {x0, y0, z0};
    b.max = {x1, y1, z1};
    item.boxes.push_back(MakeDraft(b, m, m));
  };
  float x0 = cx - lx / 2, x1 = cx + lx / 2, y0 = cy - ly / 2, y1 = cy + ly / 2;
  add(x0, x1, y0, y1, 0.72f, 0.76f, Material::kWood);
  for (float x : {x0 + 0.04f, x1 - 0.09f})
    for (float y : {y0 + 0.04f, y1 - 0.09f}) add(x, x + 0.05f, y, y + 0.05f, 0, 0.72f, Material::kDark);
  item.footprint = FootprintOf(item.boxes);
  return item;
}

bool Overlaps(const Rect2& a, const Rect2& b, float gap) {
  return a.x0 < b.x1 + gap && a.x1 > b.x0 - gap && a.y0 < b.y1 + gap && a.y1 > b.y0 - gap;
}

// Where each face's texture lies and how big it is.
struct FaceGeometry {
  int axis;
  float plane;
  int u_axis, v_axis;
  float u0, u1, v0, v1;  // world extents
  bool vertical;
  std::array<float, 3> normal;  // towards the side it is seen from
};

FaceGeometry GeometryOf(const Box& b, int face, bool inside) {
  FaceGeometry g;
  g.axis = face / 2;
  bool positive = face % 2 == 1;
  g.plane = positive ? b.max[g.axis] : b.min[g.axis];
  g.vertical = g.axis != 2;
  g.u_axis = g.axis == 0 ? 1 : 0;
  g.v_axis = g.axis == 2 ? 1 : 2;
  g.u0 = b.min[g.u_axis];
  g.u1 = b.max[g.u_axis];
  g.v0 = b.min[g.v_axis];
  g.v1 = b.max[g.v_axis];
  g.normal = {0, 0, 0};
  g.normal[g.axis] = (positive != inside) ? 1.0f : -1.0f;
  return g;
}

class SceneBuilder {
 public:
  SceneBuilder(const SceneOptions& o, Scene& scene) : o_(o), scene_(scene) {}

  // Registers one face; its texture is painted and lit by Run(). Returns the
  // face map index.
  int AddFace(const Box& b, int face, bool inside, Material material, uint32_t seed,
              const std::vector<WallFeature>* wall_features = nullptr,
              const std::vector<std::array<float, 2>>* panels = nullptr, const Rect2* rug = nullptr) {
    Job job;
    job.box = b;
    job.face = face;
    job.inside = inside;
    job.material = material;
    job.seed = seed;
    if (wall_features) job.features = *wall_features;
    if (panels) job.panels = *panels;
    if (rug) job.rug = *rug;
    const int index = static_cast<int>(scene_.face_maps.size());
    job.index = index;
    scene_.face_maps.emplace_back();
    scene_.textures.emplace_back();
    jobs_.push_back(std::move(job));
    return index;
  }

  // Paints all registered faces on `threads` threads. Every face has its own
  // seed, so the result does not depend on the thread count.
  void Run(int threads) {
    std::atomic<size_t> next{0};
    auto work = [&] {
      for (size_t i = next++; i < jobs_.size(); i = next++) Paint(jobs_[i]);
    };
    std::vector<std::thread> pool;
    for (int i = 1; i < threads; ++i) pool.emplace_back(work);
    work();
    for (std::thread& t : pool) t.join();
    jobs_.clear();
  }

  std::vector<Rect2> floor_items;      // footprints of furniture on the floor
  std::vector<Rect2> raised_tops;      // table tops (shade the floor below)
  std::vector<std::array<float, 3>> fruit_centres;

 private:
  struct Job {
    Box box;
    int face = 0;
    bool inside = false;
    Material material = Material::kWood;
    uint32_t seed = 0;
    std::vector<WallFeature> features;
    std::vector<std::array<float, 2>> panels;
    std::optional<Rect2> rug;
    int index = 0;
  };

  void Paint(const Job& job) {
    FaceGeometry g = GeometryOf(job.box, job.face, job.inside);
    float w_m = std::max(g.u1 - g.u0, 0.005f), h_m = std::max(g.v1 - g.v0, 0.005f);
    float density = static_cast<float>(o_.texels_per_m);
    density = std::min(density, static_cast<float>(o_.max_texture_size) / std::max(w_m, h_m));
    int w = std::max(2, static_cast<int>(std::ceil(w_m * density)));
    int h = std::max(2, static_cast<int>(std::ceil(h_m * density)));
    PaintTarget t;
    t.Resize(w, h, w_m, h_m);
    if (job.material == Material::kWall) PaintWall(job.seed, job.features, t);
    else if (job.material == Material::kFloor && job.rug)
      PaintFloor(job.seed, job.rug->x0 - g.u0, job.rug->x1 - g.u0, job.rug->y0 - g.v0, job.rug->y1 - g.v0, t);
    else if (job.material == Material::kCeiling) PaintCeiling(job.seed, job.panels, t);
    else PaintSurface(job.material, job.seed, g.vertical, t);

    FaceMap map;
    map.u_axis = g.u_axis;
    map.v_axis = g.v_axis;
    map.u_origin = g.u0;
    map.v_flip = g.vertical;
    map.v_origin = g.vertical ? g.v1 : g.v0;
    map.texels_per_m = static_cast<float>(w) / w_m;
    Rng rng(job.seed ^ 0xDE7A11ull);
    map.detail_offset_u = static_cast<float>(rng.Uniform(0, 4096));
    map.detail_offset_v = static_cast<float>(rng.Uniform(0, 4096));
    map.detail_lod_offset = std::log2(kDetailTexelsPerM / map.texels_per_m);
    Bake(g, map, t);
    Texture tex = Texture::FromFloat(w, h, 3, t.albedo);
    tex.texels_per_m = map.texels_per_m;
    map.texture = job.index;  // one texture per face, same index
    scene_.textures[job.index] = std::move(tex);
    scene_.face_maps[job.index] = map;
  }

  std::vector<Job> jobs_;

  // Lambertian light from the point lights, ambient light darkened near
  // corners and under and beside furniture (a cheap ambient occlusion).
  void Bake(const FaceGeometry& g, const FaceMap& map, PaintTarget& t) const {
    const Box& room = scene_.room;
    const float inv_d = 1.0f / map.texels_per_m;
    for (int y = 0; y < t.height; ++y)
      for (int x = 0; x < t.width; ++x) {
        std::array<float, 3> p{};
        p[g.axis] = g.plane;
        p[g.u_axis] = map.u_origin + (x + 0.5f) * inv_d;
        p[g.v_axis] = map.v_flip ? map.v_origin - (y + 0.5f) * inv_d : map.v_origin + (y + 0.5f) * inv_d;
        float direct = 0;
        for (const PointLight& l : scene_.lights) {
          float lx = l.position[0] - p[0], ly = l.position[1] - p[1], lz = l.position[2] - p[2];
          float d2 = lx * lx + ly * ly + lz * lz;
          float ndl = (g.normal[0] * lx + g.normal[1] * ly + g.normal[2] * lz) / std::sqrt(d2);
          if (ndl > 0) direct += l.intensity * ndl / (1.0f + d2 / 9.0f);
        }
        float ao = 1.0f;
        // Room edges and corners.
        float edge = std::numeric_limits<float>::max();
        for (int a = 0; a < 3; ++a) {
          if (a == g.axis) continue;
          edge = std::min({edge, p[a] - room.min[a], room.max[a] - p[a]});
        }
        ao *= 1.0f - 0.3f * std::exp(-std::max(edge, 0.0f) / 0.25f);
        if (p[2] < 0.9f) {
          for (const Rect2& r : floor_items) {
            float d = DistToRect(p[0], p[1], r);
            if (g.axis == 2) ao *= 1.0f - 0.45f * std::exp(-d / 0.12f);
          }
          if (g.axis != 2) ao *= 1.0f - 0.3f * std::exp(-p[2] / 0.12f);  // box sides near the floor
        }
        if (g.axis == 2 && p[2] < 0.01f)
          for (const Rect2& r : raised_tops) {
            float d = DistToRect(p[0], p[1], r);
            ao *= d <= 0 ? 0.6f : 1.0f - 0.4f * std::exp(-d / 0.15f);
          }
        if (g.axis == 2 && g.normal[2] > 0)
          for (const auto& c : fruit_centres) {
            if (std::abs(p[2] - (c[2] - static_cast<float>(o_.fruit_radius_m))) > 0.02f) continue;
            float dx = p[0] - c[0], dy = p[1] - c[1];
            float r = static_cast<float>(o_.fruit_radius_m);
            ao *= 1.0f - 0.65f * std::exp(-(dx * dx + dy * dy) / (1.2f * r * r));
          }
        float light = scene_.ambient * ao + direct * (0.6f + 0.4f * ao);
        size_t i = static_cast<size_t>(y) * t.width + x;
        float e = t.emission[i];
        float s = light * (1.0f - e) + e;
        for (int c = 0; c < 3; ++c) t.albedo[3 * i + c] *= s;
      }
  }

  const SceneOptions& o_;
  Scene& scene_;
};

}  // namespace

void SceneOptions::Check() const {
  auto fail = [](const std::string& field, const std::string& problem) {
    throw Error("scene options", field, problem);
  };
  if (!(texels_per_m >= 8 && texels_per_m <= 2000)) fail("texels_per_m", "must be between 8 and 2000 texels per metre");
  if (max_texture_size < 64 || max_texture_size > 16384) fail("max_texture_size", "must be between 64 and 16384 texels");
  if (!(room_margin_m >= 1.0 && room_margin_m <= 20)) fail("room_margin_m", "must be between 1 and 20 metres");
  if (!(min_room_size_m >= 3.0 && min_room_size_m <= 100)) fail("min_room_size_m", "must be between 3 and 100 metres");
  if (!(room_height_m >= 2.0 && room_height_m <= 10)) fail("room_height_m", "must be between 2 and 10 metres");
  if (!(path_clearance_m >= 0.2 && path_clearance_m < room_margin_m))
    fail("path_clearance_m", "must be at least 0.2 m and less than room_margin_m");
  if (!(fruit_radius_m >= 0.02 && fruit_radius_m <= 0.2)) fail("fruit_radius_m", "must be between 0.02 and 0.2 metres");
}

nlohmann::json ToJson(const SceneOptions& o) {
  return {{"texture_seed", o.texture_seed},       {"texels_per_m", o.texels_per_m},
          {"max_texture_size", o.max_texture_size}, {"room_margin_m", o.room_margin_m},
          {"min_room_size_m", o.min_room_size_m}, {"room_height_m", o.room_height_m},
          {"path_clearance_m", o.path_clearance_m}, {"red_apple", o.red_apple},
          {"green_apple", o.green_apple},         {"orange", o.orange},
          {"fruit_radius_m", o.fruit_radius_m}};
}

SceneOptions SceneOptionsFromJson(const nlohmann::json& j, const std::string& where) {
  SceneOptions o;
  JsonFields f(j, "scene options", where, "scene.");
  f.Optional("texture_seed", o.texture_seed);
  f.Optional("texels_per_m", o.texels_per_m);
  f.Optional("max_texture_size", o.max_texture_size);
  f.Optional("room_margin_m", o.room_margin_m);
  f.Optional("min_room_size_m", o.min_room_size_m);
  f.Optional("room_height_m", o.room_height_m);
  f.Optional("path_clearance_m", o.path_clearance_m);
  f.Optional("red_apple", o.red_apple);
  f.Optional("green_apple", o.green_apple);
  f.Optional("orange", o.orange);
  f.Optional("fruit_radius_m", o.fruit_radius_m);
  f.RejectUnknown();
  return o;
}

nlohmann::json Scene::Describe() const {
  nlohmann::json j;
  j["room_min_m"] = room.min;
  j["room_max_m"] = room.max;
  nlohmann::json furniture = nlohmann::json::array();
  for (const Box& b : boxes) furniture.push_back({{"kind", b.kind}, {"min_m", b.min}, {"max_m", b.max}});
  j["boxes"] = furniture;
  nlohmann::json goals_j = nlohmann::json::array();
  for (const GoalSpot& g : goals)
    goals_j.push_back({{"name", g.name},
                       {"fruit", g.fruit},
                       {"fruit_centre_m", {g.fruit_centre_m.x(), g.fruit_centre_m.y(), g.fruit_centre_m.z()}},
                       {"present", g.present}});
  j["goals"] = goals_j;
  return j;
}

Scene BuildRoomScene(const std::vector<Eigen::Vector3d>& path, const SceneOptions& o, int threads) {
  o.Check();
  if (path.empty()) throw Error("scene", "", "the path to contain is empty");
  Scene scene;
  Rng rng(o.texture_seed ^ 0x4C0C0ull);

  // Room: the path's bounding box plus the margin, at least min_room_size_m.
  double x0 = path[0].x(), x1 = x0, y0 = path[0].y(), y1 = y0, z1 = path[0].z();
  for (const Eigen::Vector3d& p : path) {
    x0 = std::min(x0, p.x()); x1 = std::max(x1, p.x());
    y0 = std::min(y0, p.y()); y1 = std::max(y1, p.y());
    z1 = std::max(z1, p.z());
  }
  x0 -= o.room_margin_m; x1 += o.room_margin_m; y0 -= o.room_margin_m; y1 += o.room_margin_m;
  auto grow = [&](double& lo, double& hi) {
    double extra = o.min_room_size_m - (hi - lo);
    if (extra > 0) {
      double a = rng.Uniform(0.25, 0.75) * extra;  // not centred on the path
      lo -= a;
      hi += extra - a;
    }
  };
  grow(x0, x1);
  grow(y0, y1);
  const double height = std::max(o.room_height_m, z1 + 0.5);
  scene.room.min = {static_cast<float>(x0), static_cast<float>(y0), 0.0f};
  scene.room.max = {static_cast<float>(x1), static_cast<float>(y1), static_cast<float>(height)};
  scene.room.kind = "room";

  // Lights: two ceiling lights along the longer side.
  const bool long_x = x1 - x0 >= y1 - y0;
  for (float f : {0.3f, 0.7f}) {
    PointLight l;
    l.position = {static_cast<float>(long_x ? x0 + f * (x1 - x0) : 0.5 * (x0 + x1)),
                  static_cast<float>(long_x ? 0.5 * (y0 + y1) : y0 + f * (y1 - y0)),
                  static_cast<float>(height - 0.05)};
    l.intensity = 0.75f;
    scene.lights.push_back(l);
  }

  auto clear_of_path = [&](const Rect2& r) {
    for (const Eigen::Vector3d& p : path)
      if (DistToRect(static_cast<float>(p.x()), static_cast<float>(p.y()), r) < o.path_clearance_m) return false;
    return true;
  };
  std::vector<Item> items;
  auto fits = [&](const Item& item) {
    const Rect2& r = item.footprint;
    if (r.x0 < x0 - 1e-3 || r.x1 > x1 + 1e-3 || r.y0 < y0 - 1e-3 || r.y1 > y1 + 1e-3) return false;
    for (const Item& other : items)
      if (Overlaps(r, other.footprint, 0.15f)) return false;
    return clear_of_path(r);
  };

  // The door: reserved on one wall so that nothing stands in front of it.
  const int door_wall = rng.UniformInt(0, 3);
  WallFrame dw = WallOf(door_wall, scene.room);
  const float door_u = static_cast<float>(rng.Uniform(0.3, std::max(0.35, dw.length - 1.25)));
  int window_wall = (door_wall + rng.UniformInt(1, 3)) % 4;
  WallFrame ww = WallOf(window_wall, scene.room);
  const float window_u = static_cast<float>(rng.Uniform(0.3, std::max(0.35, ww.length - 1.6)));
  {
    Item door;
    door.kind = "door_clearance";
    door.footprint = FootprintOf({MakeDraft(WallBox(dw, door_u - 0.1f, door_u + 1.0f, 0.0f, 0.9f, 0, 2), Material::kWood, Material::kWood)});
    items.push_back(door);  // a placeholder: no boxes
  }

  // Goal spots: low tables on three different walls, one fruit each.
  int walls[4] = {0, 1, 2, 3};
  for (int i = 3; i > 0; --i) std::swap(walls[i], walls[rng.UniformInt(0, i)]);
  std::string fruits[3] = {"red_apple", "green_apple", "orange"};
  const bool present[3] = {o.red_apple, o.green_apple, o.orange};
  const char* goal_names[3] = {"G_A", "G_B", "G_C"};
  for (int g = 0; g < 3; ++g) {
    WallFrame w = WallOf(walls[g], scene.room);
    const float size = 0.45f;
    bool placed = false;
    for (int attempt = 0; attempt < 40 && !placed; ++attempt) {
      float u = static_cast<float>(rng.Uniform(0.3, std::max(0.31, w.length - size - 0.3)));
      Item table = MakeWallItem("goal_table", w, u, size, rng);
      if (!fits(table)) continue;
      items.push_back(table);
      placed = true;
      GoalSpot spot;
      spot.name = goal_names[g];
      spot.fruit = fruits[g];
      float cu = u + 0.5f * size, cd = 0.5f * size;
      spot.fruit_centre_m = Eigen::Vector3d(w.ox + w.ux * cu + w.dx * cd, w.oy + w.uy * cu + w.dy * cd,
                                            0.45 + o.fruit_radius_m);
      spot.present = present[g];
      scene.goals.push_back(spot);
    }
    if (!placed) throw Error("scene", "", "no room for goal spot " + std::string(goal_names[g]));
  }

  // Other furniture along the walls, then free-standing tables where the path leaves room.
  const char* kinds[] = {"shelf", "sofa", "dresser", "desk", "shelf"};
  for (int wall = 0; wall < 4; ++wall) {
    WallFrame w = WallOf(wall, scene.room);
    float u = static_cast<float>(rng.Uniform(0.1, 0.6));
    while (u < w.length - 0.5f) {
      std::string kind = kinds[rng.UniformInt(0, 4)];
      float width = kind == "sofa" ? static_cast<float>(rng.Uniform(1.6, 2.2))
                    : kind == "desk" ? static_cast<float>(rng.Uniform(1.0, 1.4))
                                     : static_cast<float>(rng.Uniform(0.7, 1.2));
      if (u + width > w.length - 0.1f) break;
      Item item = MakeWallItem(kind, w, u, width, rng);
      if (fits(item)) {
        items.push_back(item);
        u += width + static_cast<float>(rng.Uniform(0.3, 1.2));
      } else {
        u += 0.25f;
      }
    }
  }
  for (int attempt = 0, placed = 0; attempt < 80 && placed < 2; ++attempt) {
    float lx = static_cast<float>(rng.Uniform(0.8, 1.4)), ly = static_cast<float>(rng.Uniform(0.6, 0.9));
    if (rng.Bernoulli(0.5)) std::swap(lx, ly);
    Item t = MakeFreeTable(static_cast<float>(rng.Uniform(x0 + 1.0, x1 - 1.0)),
                           static_cast<float>(rng.Uniform(y0 + 1.0, y1 - 1.0)), lx, ly);
    if (!fits(t)) continue;
    items.push_back(t);
    ++placed;
  }

  SceneBuilder builder(o, scene);
  for (const Item& item : items)
    for (const DraftBox& d : item.boxes) {
      if (d.box.min[2] < 0.01f) builder.floor_items.push_back(Rect2{d.box.min[0], d.box.max[0], d.box.min[1], d.box.max[1]});
      else if (d.box.max[2] - d.box.min[2] < 0.1f) builder.raised_tops.push_back(Rect2{d.box.min[0], d.box.max[0], d.box.min[1], d.box.max[1]});
    }
  for (const GoalSpot& g : scene.goals)
    if (g.present)
      builder.fruit_centres.push_back({static_cast<float>(g.fruit_centre_m.x()), static_cast<float>(g.fruit_centre_m.y()),
                                       static_cast<float>(g.fruit_centre_m.z())});

  // Room faces. Walls: features (door, window) in wall u coordinates, where the
  // texture's u runs along +x or +y (not the wall frame's direction).
  auto wall_face = [](int wall) { return wall == 0 ? 2 : wall == 1 ? 1 : wall == 2 ? 3 : 0; };
  for (int wall = 0; wall < 4; ++wall) {
    std::vector<WallFeature> features;
    WallFrame w = WallOf(wall, scene.room);
    auto to_tex_u = [&](float u0, float u1, float& a, float& b) {
      // Walls 2 and 3 run against the texture's axis.
      if (wall >= 2) { a = w.length - u1; b = w.length - u0; } else { a = u0; b = u1; }
    };
    if (wall == door_wall) {
      WallFeature f{WallFeature::kDoor, 0, 0, 0.0f, 2.05f};
      to_tex_u(door_u, door_u + 0.9f, f.u0, f.u1);
      features.push_back(f);
    }
    if (wall == window_wall) {
      WallFeature f{WallFeature::kWindow, 0, 0, 0.95f, std::min(2.15f, static_cast<float>(height) - 0.3f)};
      to_tex_u(window_u, window_u + 1.3f, f.u0, f.u1);
      features.push_back(f);
    }
    int face = wall_face(wall);
    scene.room.face_map[face] =
        builder.AddFace(scene.room, face, true, Material::kWall, static_cast<uint32_t>(rng.Next()), &features);
  }
  Rect2 rug{0, 0, 0, 0};
  {
    float rw = static_cast<float>(rng.Uniform(1.4, 2.4)), rl = static_cast<float>(rng.Uniform(1.8, 3.0));
    float cx = static_cast<float>(rng.Uniform(x0 + rw / 2 + 0.3, std::max(x0 + rw / 2 + 0.31, x1 - rw / 2 - 0.3)));
    float cy = static_cast<float>(rng.Uniform(y0 + rl / 2 + 0.3, std::max(y0 + rl / 2 + 0.31, y1 - rl / 2 - 0.3)));
    rug = {cx - rw / 2, cx + rw / 2, cy - rl / 2, cy + rl / 2};
  }
  scene.room.face_map[4] = builder.AddFace(scene.room, 4, true, Material::kFloor, static_cast<uint32_t>(rng.Next()), nullptr, nullptr, &rug);
  std::vector<std::array<float, 2>> panels;
  for (const PointLight& l : scene.lights) panels.push_back({l.position[0] - scene.room.min[0], l.position[1] - scene.room.min[1]});
  scene.room.face_map[5] = builder.AddFace(scene.room, 5, true, Material::kCeiling, static_cast<uint32_t>(rng.Next()), nullptr, &panels);

  for (const Item& item : items)
    for (const DraftBox& d : item.boxes) {
      Box b = d.box;
      b.kind = item.kind;
      for (int face = 0; face < 6; ++face)
        b.face_map[face] = builder.AddFace(b, face, false, d.material[face], static_cast<uint32_t>(rng.Next()));
      scene.boxes.push_back(b);
    }

  builder.Run(std::max(1, threads));

  // Fruits.
  for (const GoalSpot& g : scene.goals) {
    if (!g.present) continue;
    Sphere s;
    s.centre = {static_cast<float>(g.fruit_centre_m.x()), static_cast<float>(g.fruit_centre_m.y()),
                static_cast<float>(g.fruit_centre_m.z())};
    s.radius = static_cast<float>(o.fruit_radius_m);
    s.name = g.fruit;
    Material m = g.fruit == "red_apple" ? Material::kRedApple : g.fruit == "green_apple" ? Material::kGreenApple : Material::kOrange;
    s.specular = g.fruit == "orange" ? 0.15f : 0.4f;
    PaintTarget t;
    t.Resize(256, 128, 6.2831853f, 3.1415927f);
    PaintSurface(m, static_cast<uint32_t>(rng.Next()), false, t);
    s.texture = static_cast<int>(scene.textures.size());
    Texture tex = Texture::FromFloat(256, 128, 3, t.albedo);
    tex.texels_per_m = 256.0f / (6.2831853f * s.radius);
    scene.textures.push_back(std::move(tex));
    scene.spheres.push_back(s);
  }

  const int detail_size = 256;
  scene.detail = Texture::FromFloat(detail_size, detail_size, 1, PaintDetail(detail_size, static_cast<uint32_t>(rng.Next())), true);
  scene.detail_texels_per_m = kDetailTexelsPerM;
  return scene;
}

}  // namespace egonav::sim
