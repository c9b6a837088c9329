#include "semloc/synth/scene.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <utility>

namespace semloc {

nlohmann::json poseJson(const Rigid3& T) {
  const Eigen::Quaterniond q(T.rotation());
  const Eigen::Vector3d t = T.translation();
  return {{"t", {t.x(), t.y(), t.z()}}, {"q_xyzw", {q.x(), q.y(), q.z(), q.w()}}};
}

namespace {

int texW(double metres) {
  return std::max(4, static_cast<int>(std::lround(metres / TextureFactory::kTexelM)));
}

}  // namespace

nlohmann::json SceneObject::toJson() const {
  const ClassSet classes = ClassSet::defaultIss();
  const SemanticClass* c = classes.findById(class_id);
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e9), hi = -lo;
  for (const BoxPart& p : parts) {
    for (int k = 0; k < 8; ++k) {
      const Eigen::Vector3d corner(k & 1 ? p.half.x() : -p.half.x(),
                                   k & 2 ? p.half.y() : -p.half.y(),
                                   k & 4 ? p.half.z() : -p.half.z());
      const Eigen::Vector3d q = p.center + p.R * corner;
      lo = lo.cwiseMin(q);
      hi = hi.cwiseMax(q);
    }
  }
  const Eigen::Vector3d size = hi - lo;
  nlohmann::json j = {{"id", id},
                      {"name", name},
                      {"kind", kind},
                      {"class", c ? nlohmann::json(c->name) : nlohmann::json(nullptr)},
                      {"movable", movable},
                      {"wall", wall},
                      {"footprint_center", {footprint_center.x(), footprint_center.y()}},
                      {"size", {size.x(), size.y(), size.z()}},
                      {"pose", poseJson(pose)}};
  return j;
}

const SceneObject* SceneState::find(int id) const {
  for (const auto& o : objects)
    if (o.id == id) return &o;
  return nullptr;
}
SceneObject* SceneState::find(int id) {
  for (auto& o : objects)
    if (o.id == id) return &o;
  return nullptr;
}

int SynthWorld::addTexture(const cv::Mat& gray8) {
  textures.emplace_back(gray8);
  return static_cast<int>(textures.size()) - 1;
}

Rigid3 SynthWorld::wallFrame(int wall, double u, double v) const {
  const WallFace& f = walls.at(wall);
  Rigid3 T = Rigid3::Identity();
  Eigen::Matrix3d R;
  R.col(0) = f.ex;
  R.col(1) = f.ey;
  R.col(2) = f.ez;
  T.linear() = R;
  T.translation() = f.origin + u * f.ex + v * f.ey;
  return T;
}

Eigen::Vector3d SynthWorld::wallPoint(int wall, double u, double v) const {
  const WallFace& f = walls.at(wall);
  return f.origin + u * f.ex + v * f.ey;
}

Eigen::Vector2d SynthWorld::wallCoords(int wall, const Eigen::Vector3d& p) const {
  const WallFace& f = walls.at(wall);
  return {(p - f.origin).dot(f.ex), (p - f.origin).dot(f.ey)};
}

nlohmann::json SynthWorld::toJson() const {
  nlohmann::json walls_j = nlohmann::json::array();
  for (const WallFace& f : walls)
    walls_j.push_back({{"name", f.name},
                       {"origin", {f.origin.x(), f.origin.y(), f.origin.z()}},
                       {"ex", {f.ex.x(), f.ex.y(), f.ex.z()}},
                       {"ey", {f.ey.x(), f.ey.y(), f.ey.z()}},
                       {"width", f.width},
                       {"height", f.height},
                       {"panels", f.panel_textures.size()}});
  nlohmann::json objs = nlohmann::json::array();
  for (const auto& o : year0.objects) objs.push_back(o.toJson());
  return {{"module",
           {{"length", length},
            {"width", width},
            {"height", height},
            {"frame", "x along the module from the aft end (0) to the forward end; z overhead"}}},
          {"walls", walls_j},
          {"textures", {{"real_images", real_textures}, {"texel_m", TextureFactory::kTexelM}}},
          {"classes", classes.toJson()},
          {"objects", objs}};
}

void ObjectFactory::mount(SceneObject& o, int wall, double u, double v) const {
  o.wall = wall;
  o.footprint_center = {u, v};
  o.pose = w_.wallFrame(wall, u, v);
}

namespace {

// A box's half extents, each uniform in its [lo, hi], drawn z first (last argument first).
Eigen::Vector3d randomHalf(SynthRng& rng, std::pair<double, double> x, std::pair<double, double> y,
                           std::pair<double, double> z) {
  const double hz = uniform(rng, z.first, z.second);
  const double hy = uniform(rng, y.first, y.second);
  return {uniform(rng, x.first, x.second), hy, hz};
}

}  // namespace

SceneObject ObjectFactory::make(SynthRng& rng, const std::string& kind) {
  SceneObject o;
  o.id = w_.next_object_id++;
  o.kind = kind;
  const ClassSet& cs = w_.classes;
  const SemanticClass* c = cs.findByName(kind);
  o.class_id = c ? c->id : -1;
  o.movable = kind == "cargo_bag" || kind == "laptop" || kind == "stowage" || kind == "flag";
  o.name = kind + "_" + std::to_string(o.id);
  auto box = [&](Eigen::Vector3d half, int front, int side, double z_extra = 0.0) {
    BoxPart p;
    p.half = half;
    p.center = {0, 0, -half.z() - 0.001 - z_extra};
    p.tex_front = front;
    p.tex_side = side;
    return p;
  };
  if (kind == "handrail") {
    const int t = w_.addTexture(t_.handrail(rng));
    const double len = uniform(rng, 0.4, 0.7);
    o.parts.push_back(box({len / 2, 0.015, 0.015}, t, t, 0.05));
    for (double s : {-1.0, 1.0}) {
      BoxPart p = box({0.012, 0.012, 0.027}, t, t);
      p.center.x() = s * (len / 2 - 0.06);
      o.parts.push_back(p);
    }
    o.footprint_half = {len / 2, 0.02};
  } else if (kind == "vent") {
    const int side = w_.addTexture(t_.plain(rng, 32, 32, 150, 2));
    const double hy = uniform(rng, 0.1, 0.19);  // last argument first
    const Eigen::Vector3d half(uniform(rng, 0.16, 0.3), hy, 0.015);
    o.parts.push_back(
        box(half, w_.addTexture(t_.vent(rng, texW(2 * half.x()), texW(2 * half.y()))), side));
    o.footprint_half = half.head<2>();
  } else if (kind == "light") {
    const int side = w_.addTexture(t_.plain(rng, 32, 8, 170, 2));  // last argument first
    BoxPart p = box({0.3, 0.075, 0.015}, w_.addTexture(t_.lightPanel(rng)), side);
    p.emissive = true;
    o.parts.push_back(p);
    o.footprint_half = {0.3, 0.075};
  } else if (kind == "hatch") {
    const int side = w_.addTexture(t_.plain(rng, 64, 16, 140, 2));  // last argument first
    o.parts.push_back(box({0.5, 0.5, 0.04}, w_.addTexture(t_.hatch(rng)), side));
    o.footprint_half = {0.5, 0.5};
  } else if (kind == "dock") {
    const int side = w_.addTexture(t_.plain(rng, 64, 32, 160, 3));  // last argument first
    o.parts.push_back(box({0.25, 0.175, 0.1}, w_.addTexture(t_.dock(rng)), side));
    o.footprint_half = {0.25, 0.175};
  } else if (kind == "sign") {
    const int side = w_.addTexture(t_.plain(rng, 8, 8, 200, 1));  // last argument first
    o.parts.push_back(box({0.125, 0.06, 0.002}, w_.addTexture(t_.sign(rng)), side));
    o.footprint_half = {0.125, 0.06};
  } else if (kind == "cargo_bag") {
    const Eigen::Vector3d half = randomHalf(rng, {0.22, 0.3}, {0.15, 0.2}, {0.1, 0.14});
    const int side = w_.addTexture(t_.fabric(rng, 160, 160, uniformInt(rng, 170, 210)));
    o.parts.push_back(
        box(half, w_.addTexture(t_.cargoBag(rng, texW(2 * half.x()), texW(2 * half.y()))), side));
    o.footprint_half = half.head<2>();
  } else if (kind == "stowage") {
    const Eigen::Vector3d half = randomHalf(rng, {0.2, 0.35}, {0.15, 0.25}, {0.1, 0.18});
    const int side = w_.addTexture(t_.fabric(rng, 160, 160, uniformInt(rng, 140, 190)));
    o.parts.push_back(
        box(half, w_.addTexture(t_.stowage(rng, texW(2 * half.x()), texW(2 * half.y()))), side));
    o.footprint_half = half.head<2>();
  } else if (kind == "laptop") {
    const int side = w_.addTexture(t_.plain(rng, 32, 32, 50, 2));
    BoxPart base = box({0.17, 0.12, 0.01}, w_.addTexture(t_.laptopBase(rng)), side);
    base.center.y() = 0.05;
    o.parts.push_back(base);
    const double a = uniform(rng, 0.5, 0.8);  // screen opening angle from the wall plane
    const Eigen::Vector3d up(0, -std::cos(a), -std::sin(a));
    BoxPart screen;
    screen.half = {0.17, 0.11, 0.006};
    screen.R.col(0) = Eigen::Vector3d::UnitX();
    screen.R.col(1) = -up;
    screen.R.col(2) = Eigen::Vector3d::UnitX().cross(-up);
    screen.center =
        Eigen::Vector3d(0, -0.07, -0.025) + up * 0.11 + screen.R.col(2) * screen.half.z();
    screen.tex_front = w_.addTexture(t_.laptopScreen(rng));
    screen.tex_side = side;
    o.parts.push_back(screen);
    o.footprint_half = {0.17, 0.18};
  } else if (kind == "cable") {
    const int t = w_.addTexture(t_.plain(rng, 64, 4, uniformInt(rng, 30, 60), 2));
    const double len = uniform(rng, 0.8, 2.4);
    BoxPart p = box({len / 2, 0.006, 0.006}, t, t, 0.008);
    const double ang = gaussian(rng, 0.12);
    p.R = Eigen::AngleAxisd(ang, Eigen::Vector3d::UnitZ()).matrix();
    o.parts.push_back(p);
    o.footprint_half = {len / 2, 0.05};
  } else if (kind == "flag") {
    o.parts.push_back(box({0.15, 0.08, 0.0015}, w_.addTexture(t_.flag()),
                          w_.addTexture(t_.plain(rng, 8, 8, 120, 1))));
    o.footprint_half = {0.15, 0.08};
  }
  return o;
}

void ObjectFactory::turnUpright(SceneObject& o) {
  const Eigen::Matrix3d Rz = Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitZ()).matrix();
  for (BoxPart& p : o.parts) {
    p.R = Rz * p.R;
    p.center = Rz * p.center;
  }
  std::swap(o.footprint_half.x(), o.footprint_half.y());
}

bool ObjectFactory::placeNear(SynthRng& rng, SceneObject& o, const SceneState& state, int wall,
                              double u, double v, double radius, int ignore_id) const {
  const WallFace& f = w_.walls.at(wall);
  double depth = 0;
  for (const auto& p : o.parts) depth = std::max(depth, -p.center.z() + p.half.z());
  const double mu = o.footprint_half.x() + depth + 0.03;
  const double mv = o.footprint_half.y() + depth + 0.03;
  if (2 * mu >= f.width || 2 * mv >= f.height) return false;
  for (int attempt = 0; attempt < 80; ++attempt) {
    const double r = radius * (attempt < 40 ? 1.0 : 1.6);
    const double cu = std::clamp(u + uniform(rng, -r, r), mu, f.width - mu);
    const double cv = std::clamp(v + uniform(rng, -r, r), mv, f.height - mv);
    bool free = true;
    if (o.kind != "cable") {
      for (const auto& other : state.objects) {
        if (other.id == ignore_id || other.id == o.id || other.wall != wall ||
            other.kind == "cable" || other.kind == "rack_change")
          continue;
        if (std::abs(other.footprint_center.x() - cu) <
                other.footprint_half.x() + o.footprint_half.x() + 0.03 &&
            std::abs(other.footprint_center.y() - cv) <
                other.footprint_half.y() + o.footprint_half.y() + 0.03) {
          free = false;
          break;
        }
      }
    }
    if (free) {
      mount(o, wall, cu, cv);
      return true;
    }
  }
  return false;
}

SynthWorld buildSynthWorld(uint64_t seed, const TextureFactory& textures) {
  SynthWorld w;
  w.real_textures = textures.usesRealImages();
  const double L = w.length, W = w.width, H = w.height;
  using V = Eigen::Vector3d;
  w.walls[0] = {"port", V(0, W / 2, H / 2), V(1, 0, 0), V(0, 0, -1), V(0, 1, 0), L, H, 0, {}, {}};
  w.walls[1] = {
      "starboard", V(L, -W / 2, H / 2), V(-1, 0, 0), V(0, 0, -1), V(0, -1, 0), L, H, 0, {}, {}};
  w.walls[2] = {"overhead", V(0, -W / 2, H / 2), V(1, 0, 0), V(0, 1, 0), V(0, 0, 1), L, W, 0, {},
                {}};
  w.walls[3] = {"deck", V(0, W / 2, -H / 2), V(1, 0, 0), V(0, -1, 0), V(0, 0, -1), L, W, 0, {}, {}};
  w.walls[4] = {"aft", V(0, -W / 2, H / 2), V(0, 1, 0), V(0, 0, -1), V(-1, 0, 0), W, H, 0, {}, {}};
  w.walls[5] = {"forward", V(L, W / 2, H / 2), V(0, -1, 0), V(0, 0, -1), V(1, 0, 0), W, H, 0, {},
                {}};

  SynthRng rng(mixSeed(seed, 0x5CE4E));
  for (int i = 0; i < 6; ++i) {
    WallFace& f = w.walls[i];
    const int panels = i < 4 ? 9 : 1;
    f.panel_width = f.width / panels;
    for (int p = 0; p < panels; ++p) {
      const int tw = texW(f.panel_width), th = texW(f.height);
      f.panel_regions.emplace_back();
      f.panel_textures.push_back(
          w.addTexture(i < 4 ? textures.rackPanel(rng, tw, th, &f.panel_regions.back())
                             : textures.endWall(rng, tw, th)));
    }
  }

  ObjectFactory make(w, textures);
  SceneState& s = w.year0;
  auto add = [&](const std::string& kind, int wall, double u, double v, double radius) {
    SceneObject o = make.make(rng, kind);
    if (make.placeNear(rng, o, s, wall, u, v, radius)) s.objects.push_back(std::move(o));
  };
  // Static structure first (it is what the walls are built around).
  for (int wall : {4, 5}) {
    SceneObject o = make.make(rng, "hatch");
    make.mount(o, wall, W / 2, H / 2);
    s.objects.push_back(std::move(o));
  }
  for (int i = 0; i < 7; ++i) add("light", 2, 0.8 + i * 1.4, i % 2 ? 0.25 : W - 0.25, 0.05);
  {
    SceneObject dock = make.make(rng, "dock");
    make.mount(dock, 1, 1.3, 1.15);  // starboard wall near the forward end (x = 8.7)
    s.objects.push_back(std::move(dock));
  }
  // Handrails as in the JEM: around both hatches, on most rack seams (upright), and along the
  // top and bottom of the racks.
  for (int wall : {4, 5}) {
    for (double side : {-1.0, 1.0}) {
      SceneObject up = make.make(rng, "handrail");
      ObjectFactory::turnUpright(up);
      make.mount(up, wall, W / 2 + side * 0.64, H / 2);
      s.objects.push_back(std::move(up));
      SceneObject across = make.make(rng, "handrail");
      make.mount(across, wall, W / 2, H / 2 + side * 0.62);
      s.objects.push_back(std::move(across));
    }
  }
  for (int wall = 0; wall < 4; ++wall) {
    const WallFace& f = w.walls[wall];
    for (int seam = 1; seam < 9; ++seam) {
      if (!chance(rng, 0.7)) continue;
      SceneObject o = make.make(rng, "handrail");
      ObjectFactory::turnUpright(o);
      const double v = uniform(rng, 0.55, f.height - 0.55);
      if (make.placeNear(rng, o, s, wall, seam * f.panel_width, v, 0.02))
        s.objects.push_back(std::move(o));
    }
    for (int i = 0; i < 8; ++i)
      add("handrail", wall, uniform(rng, 0.6, L - 0.6), i % 2 ? 0.22 : f.height - 0.22, 0.3);
  }
  // An object at a random place on a wall: (along, height) drawn height first (last argument
  // first).
  auto addAt = [&](const std::string& kind, int wall, double u0, double u1, double h0, double h1,
                   double clearance) {
    const double height = uniform(rng, h0, h1);
    add(kind, wall, uniform(rng, u0, u1), height, clearance);
  };
  for (int i = 0; i < 30; ++i)
    addAt("vent", std::array<int, 3>{0, 1, 3}[i % 3], 0.5, L - 0.5, 0.4, 1.7, 0.4);
  for (int i = 0; i < 40; ++i) addAt("sign", i % 4, 0.4, L - 0.4, 0.3, 1.8, 0.4);
  add("sign", 4, 0.35, 0.35, 0.1);
  add("sign", 5, 1.75, 0.35, 0.1);
  // Movable objects and clutter.
  add("flag", 0, 6.6, 0.75, 0.1);
  for (int i = 0; i < 9; ++i)
    addAt("cargo_bag", std::array<int, 4>{0, 1, 3, 2}[i % 4], 0.7, L - 0.7, 0.5, 1.6, 0.5);
  for (int i = 0; i < 3; ++i) addAt("laptop", i % 2, 1.0, L - 1.0, 0.6, 1.4, 0.5);
  for (int i = 0; i < 5; ++i) addAt("stowage", (i + 1) % 4, 0.7, L - 0.7, 0.5, 1.6, 0.5);
  for (int i = 0; i < 8; ++i) addAt("cable", i % 4, 1.5, L - 1.5, 0.3, 1.8, 0.2);
  return w;
}

namespace {

// Distance from q (box frame, centred) to the surface of the box of half extents h.
double boxSurfaceDistance(const Eigen::Vector3d& q, const Eigen::Vector3d& h) {
  const Eigen::Vector3d d = q.cwiseAbs() - h;
  if (d.maxCoeff() > 0) return d.cwiseMax(0.0).norm();  // outside
  return -d.maxCoeff();                                 // inside: nearest face
}

}  // namespace

double distanceToSurface(const SynthWorld& world, const SceneState& state,
                         const Eigen::Vector3d& p) {
  const Eigen::Vector3d module_half(world.length / 2, world.width / 2, world.height / 2);
  double best = boxSurfaceDistance(p - Eigen::Vector3d(world.length / 2, 0, 0), module_half);
  for (const SceneObject& o : state.objects)
    for (const BoxPart& b : o.parts) {
      const Eigen::Matrix3d R = o.pose.rotation() * b.R;  // world_from_part
      const Eigen::Vector3d c = o.pose * b.center;
      best = std::min(best, boxSurfaceDistance(R.transpose() * (p - c), b.half));
    }
  return best;
}

}  // namespace semloc
