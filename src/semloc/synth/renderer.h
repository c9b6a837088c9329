#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <vector>

#include "semloc/camera/camera.h"
#include "semloc/geometry/pose.h"
#include "semloc/synth/scene.h"

namespace semloc {

// Lighting of one session: ambient plus the light panels of the scene (point lights in front of
// them), times a per-session gain and a linear gradient along the module.
struct Lighting {
  double ambient = 0.42;
  double light_strength = 0.75;  // per light panel
  double light_falloff_m = 1.3;  // distance at which a light's contribution halves
  double gain = 1.0;
  Eigen::Vector3d gradient = Eigen::Vector3d::Zero();  // relative change per metre from centre
  double vignetting = 0.35;     // 1 - brightness at 60 degrees off axis (lens falloff)
  std::vector<int> lights_off;  // object ids of light panels switched off

  void Check() const;
  nlohmann::json toJson() const;
};

// What one render returns.
struct RenderOutput {
  cv::Mat radiance;  // CV_32F gray values (0..255 nominal), noise free
  cv::Mat ids;       // CV_16U object id per pixel; 0 = module wall
  // Per object id (indexable by id; size = max id + 1): visible pixels, and pixels the object
  // would cover if nothing occluded it (both within the image).
  std::vector<int> visible, unoccluded;
};

// A CPU ray caster for the module: per-pixel rays of any camera model (FOV, radtan, pinhole),
// an analytic module box, oriented textured boxes culled per 16x16 tile, mip-mapped trilinear
// texture filtering with a per-pixel level of detail, diffuse lighting. One instance renders
// many frames and may be shared by threads (render is const).
class Renderer {
 public:
  Renderer(const SynthWorld& world, const Camera& camera);
  const Camera& camera() const { return camera_; }

  RenderOutput render(const SceneState& state, const Rigid3& T_world_cam,
                      const Lighting& lighting) const;

 private:
  struct Tile {
    Eigen::Vector3f axis;
    float cos_half = 1, sin_half = 0;
    int x0 = 0, y0 = 0, x1 = 0, y1 = 0;
  };
  const SynthWorld& world_;
  Camera camera_;
  std::vector<Eigen::Vector3f> dirs_;  // unit ray per pixel (camera frame)
  std::vector<float> pixel_angle_;     // angular size of each pixel (radians)
  std::vector<Tile> tiles_;
};

// Sensor model: shot + read noise (seeded), quantisation to 8 bits.
cv::Mat applySensorNoise(const cv::Mat& radiance, double read_sigma, uint64_t seed);

// Maps a raw (distorted) image to the undistorted pinhole image of `rectified` (same focal
// length, principal point at the centre): what the Astrobee dataset's `gray/` images are.
class Rectifier {
 public:
  Rectifier(const Camera& raw, const Camera& rectified);
  const Camera& raw() const { return raw_; }
  const Camera& rectified() const { return rect_; }
  cv::Mat rectifyImage(const cv::Mat& raw_image) const;  // bilinear
  cv::Mat rectifyIds(const cv::Mat& raw_ids) const;      // nearest

 private:
  Camera raw_, rect_;
  cv::Mat map_x_, map_y_;
};

// The undistorted camera of a raw camera: same focal lengths, principal point at the centre,
// height cropped as in the Astrobee dataset (960 -> 880 rows at full size).
Camera rectifiedCamera(const Camera& raw);

}  // namespace semloc
