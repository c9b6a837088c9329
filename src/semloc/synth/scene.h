#pragma once

#include <Eigen/Core>
#include <array>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "semloc/geometry/pose.h"
#include "semloc/semantic/classes.h"
#include "semloc/synth/synth_options.h"
#include "semloc/synth/texture.h"
#include "semloc/synth/texture_gen.h"

namespace semloc {

// A textured box, part of an object. Part frame (relative to the object frame): x = texture
// right, y = texture down, z = into the wall; the front face is the -z face.
struct BoxPart {
  Eigen::Vector3d center = Eigen::Vector3d::Zero();
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();  // object_from_part rotation
  Eigen::Vector3d half = Eigen::Vector3d::Constant(0.05);
  int tex_front = -1;  // texture index in SynthWorld::textures
  int tex_side = -1;
  bool emissive = false;  // light panels
};

// An object of the scene. Its frame is a wall-mounted frame: origin at the centre of its
// footprint on the wall surface, x along the wall, y "down" the wall, z into the wall.
struct SceneObject {
  int id = 0;         // > 0; stable across sessions (a moved object keeps its id)
  std::string name;   // e.g. "cargo_bag_3"
  std::string kind;   // handrail vent light hatch dock sign cargo_bag laptop cable stowage flag
                      // rack_change (a changed rack-front region, flush with the wall)
  int class_id = -1;  // class in ClassSet::defaultIss(), -1 = unlabelled clutter
  bool movable = false;
  int wall = -1;                                               // wall index it is mounted on
  Eigen::Vector2d footprint_center = Eigen::Vector2d::Zero();  // wall coordinates (m)
  Eigen::Vector2d footprint_half = Eigen::Vector2d::Zero();
  Rigid3 pose = Rigid3::Identity();  // world_from_object
  std::vector<BoxPart> parts;

  nlohmann::json toJson() const;
};

// One state of the scene: what objects are where (year 0, or a later session).
struct SceneState {
  std::vector<SceneObject> objects;
  const SceneObject* find(int id) const;
  SceneObject* find(int id);
};

// A wall of the module: a rectangle with texture frame ex (right), ey (down), ez (into the wall,
// i.e. outward from the module). Long walls are split along ex into rack panels.
struct WallFace {
  std::string name;
  Eigen::Vector3d origin, ex, ey, ez;  // origin: the top-left corner seen from inside
  double width = 0, height = 0;        // metres along ex, ey
  double panel_width = 0;              // metres per panel
  std::vector<int> panel_textures;     // texture index per panel
  std::vector<std::vector<PanelRegion>> panel_regions;  // changeable regions per panel
};

// The static world: module geometry, textures and the year-0 scene.
struct SynthWorld {
  double length = 10.0, width = 2.1, height = 2.1;  // x, y, z extents; module spans x in
                                                    // [0, length], y, z centred on 0
  std::array<WallFace, 6> walls;  // 0 port (+y), 1 starboard (-y), 2 overhead (+z), 3 deck (-z),
                                  // 4 aft end (x = 0), 5 forward end (x = length)
  std::vector<Texture> textures;
  SceneState year0;
  ClassSet classes = ClassSet::defaultIss();
  bool real_textures = false;
  int next_object_id = 1;

  int addTexture(const cv::Mat& gray8);
  // Pose of a wall-mounted object frame at wall coordinates (u, v) metres.
  Rigid3 wallFrame(int wall, double u, double v) const;
  // Point on a wall at wall coordinates (u, v).
  Eigen::Vector3d wallPoint(int wall, double u, double v) const;
  // Wall coordinates (u, v) of a world point on (or near) a wall.
  Eigen::Vector2d wallCoords(int wall, const Eigen::Vector3d& p) const;
  nlohmann::json toJson() const;
};

// Factory of objects (geometry + textures); adds their textures to the world.
class ObjectFactory {
 public:
  ObjectFactory(SynthWorld& world, const TextureFactory& textures) : w_(world), t_(textures) {}
  SceneObject make(SynthRng& rng, const std::string& kind);
  // Turns `o` by 90 degrees on its wall (a vertical handrail), before mounting it.
  static void turnUpright(SceneObject& o);
  // Mounts `o` on `wall` with its footprint centred at (u, v).
  void mount(SceneObject& o, int wall, double u, double v) const;
  // Finds a free spot for `o` on `wall` near (u, v) within `radius` (m), avoiding the footprints
  // of `state`'s objects on that wall (ignoring `ignore_id`); returns false when none is found.
  bool placeNear(SynthRng& rng, SceneObject& o, const SceneState& state, int wall, double u,
                 double v, double radius, int ignore_id = -1) const;

 private:
  SynthWorld& w_;
  const TextureFactory& t_;
};

// Distance (metres) from a world point to the nearest surface of the scene: the six walls of the
// module box and the faces of every box part of `state`'s objects (the geometry the renderer
// ray-casts). Exact: for a point inside a box, the distance to its nearest face; outside, the
// Euclidean distance to the box.
double distanceToSurface(const SynthWorld& world, const SceneState& state,
                         const Eigen::Vector3d& p_world);

// Builds the module and its year-0 scene from a seed.
// A pose as scene.json / changes.json store it: {"t": [x, y, z], "q_xyzw": [x, y, z, w]}.
nlohmann::json poseJson(const Rigid3& T);

SynthWorld buildSynthWorld(uint64_t seed, const TextureFactory& textures);

}  // namespace semloc
