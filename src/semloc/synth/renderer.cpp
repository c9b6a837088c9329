#include "semloc/synth/renderer.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>
#include <opencv2/imgproc.hpp>

#include "semloc/util/error.h"

namespace semloc {

namespace {

constexpr int kTile = 16;

struct WorldBox {
  Eigen::Matrix3f Rt;  // world -> box
  Eigen::Matrix3f R;   // box -> world
  Eigen::Vector3f o;   // camera centre in the box frame
  Eigen::Vector3f half;
  Eigen::Vector3f c_cam;  // centre in the camera frame (culling)
  float radius = 0;
  const Texture* front = nullptr;
  const Texture* side = nullptr;
  bool emissive = false;
  int id = 0;
};

struct PointLight {
  Eigen::Vector3f p;
  float strength;
};

}  // namespace

void Lighting::Check() const {
  require(ambient >= 0 && light_strength >= 0 && gain > 0 && light_falloff_m > 0,
          "lighting: ambient, strength, gain and falloff must be non-negative (gain > 0)");
  require(vignetting >= 0 && vignetting < 1, "lighting: vignetting must be in [0, 1)");
}

nlohmann::json Lighting::toJson() const {
  return {{"ambient", ambient},
          {"light_strength", light_strength},
          {"light_falloff_m", light_falloff_m},
          {"gain", gain},
          {"gradient_per_m", {gradient.x(), gradient.y(), gradient.z()}},
          {"vignetting", vignetting},
          {"lights_off", lights_off}};
}

Renderer::Renderer(const SynthWorld& world, const Camera& camera) : world_(world), camera_(camera) {
  camera_.Check();
  const int W = camera_.width, H = camera_.height;
  dirs_.resize(static_cast<size_t>(W) * H);
  pixel_angle_.resize(dirs_.size());
  for (int y = 0; y < H; ++y)
    for (int x = 0; x < W; ++x) {
      const Eigen::Vector3d d = camera_.unproject({x, y}).normalized();
      const Eigen::Vector3d dx = camera_.unproject({x + 1.0, y}).normalized();
      const Eigen::Vector3d dy = camera_.unproject({x, y + 1.0}).normalized();
      dirs_[static_cast<size_t>(y) * W + x] = d.cast<float>();
      pixel_angle_[static_cast<size_t>(y) * W + x] =
          static_cast<float>(std::max((dx - d).norm(), (dy - d).norm()));
    }
  for (int ty = 0; ty < H; ty += kTile)
    for (int tx = 0; tx < W; tx += kTile) {
      Tile t;
      t.x0 = tx;
      t.y0 = ty;
      t.x1 = std::min(W, tx + kTile);
      t.y1 = std::min(H, ty + kTile);
      Eigen::Vector3f axis = Eigen::Vector3f::Zero();
      for (int y = t.y0; y < t.y1; ++y)
        for (int x = t.x0; x < t.x1; ++x) axis += dirs_[static_cast<size_t>(y) * W + x];
      axis.normalize();
      float cmin = 1;
      for (int y = t.y0; y < t.y1; ++y)
        for (int x = t.x0; x < t.x1; ++x)
          cmin = std::min(cmin, axis.dot(dirs_[static_cast<size_t>(y) * W + x]));
      // Widen by one pixel's angle so that pixel footprints at the tile border are covered.
      const float half = std::acos(std::clamp(cmin, -1.f, 1.f)) + 0.01f;
      t.axis = axis;
      t.cos_half = std::cos(half);
      t.sin_half = std::sin(half);
      tiles_.push_back(t);
    }
}

RenderOutput Renderer::render(const SceneState& state, const Rigid3& T_world_cam,
                              const Lighting& lighting) const {
  const int W = camera_.width, H = camera_.height;
  const Eigen::Matrix3f Rwc = T_world_cam.rotation().cast<float>();
  const Eigen::Vector3f o = T_world_cam.translation().cast<float>();
  const Eigen::Matrix3f Rcw = Rwc.transpose();

  int max_id = 0;
  for (const auto& ob : state.objects) max_id = std::max(max_id, ob.id);
  std::vector<WorldBox> boxes;
  std::vector<PointLight> lights;
  for (const SceneObject& ob : state.objects) {
    const bool off = std::find(lighting.lights_off.begin(), lighting.lights_off.end(), ob.id) !=
                     lighting.lights_off.end();
    for (const BoxPart& p : ob.parts) {
      WorldBox b;
      const Eigen::Matrix3d R = ob.pose.rotation() * p.R;
      const Eigen::Vector3d c = ob.pose * p.center;
      b.R = R.cast<float>();
      b.Rt = b.R.transpose();
      b.o = b.Rt * (o - c.cast<float>());
      b.half = p.half.cast<float>();
      b.c_cam = Rcw * (c.cast<float>() - o);
      b.radius = b.half.norm();
      b.front = p.tex_front >= 0 ? &world_.textures.at(p.tex_front) : nullptr;
      b.side = p.tex_side >= 0 ? &world_.textures.at(p.tex_side) : b.front;
      b.emissive = p.emissive && !off;
      b.id = ob.id;
      boxes.push_back(b);
      if (p.emissive && !off) {
        const Eigen::Vector3d lp = ob.pose * (p.center - Eigen::Vector3d(0, 0, p.half.z() + 0.05));
        lights.push_back({lp.cast<float>(), static_cast<float>(lighting.light_strength)});
      }
    }
  }

  RenderOutput out;
  out.radiance.create(H, W, CV_32F);
  out.ids.create(H, W, CV_16U);
  out.visible.assign(max_id + 1, 0);
  out.unoccluded.assign(max_id + 1, 0);
  std::vector<int> last_pixel(max_id + 1, -1);

  const float L = static_cast<float>(world_.length);
  const float hw = static_cast<float>(world_.width / 2), hh = static_cast<float>(world_.height / 2);
  const Eigen::Vector3f centre(L / 2, 0, 0);
  const Eigen::Vector3f grad = lighting.gradient.cast<float>();
  const float inv_f2 =
      static_cast<float>(1.0 / (lighting.light_falloff_m * lighting.light_falloff_m));
  const float ambient = static_cast<float>(lighting.ambient);
  const float gain = static_cast<float>(lighting.gain);
  const float vig = static_cast<float>(lighting.vignetting / (1.0 - 0.0625));  // cos^4(60) = 1/16
  constexpr float kInf = std::numeric_limits<float>::infinity();

  std::vector<int> cand;
  for (const Tile& t : tiles_) {
    cand.clear();
    for (size_t i = 0; i < boxes.size(); ++i) {
      const WorldBox& b = boxes[i];
      const float dist = b.c_cam.norm();
      if (dist <= b.radius + 1e-3f) {
        cand.push_back(static_cast<int>(i));
        continue;
      }
      // Sphere-cone test: angle(axis, centre) <= half + asin(r / dist).
      const float cos_c = t.axis.dot(b.c_cam) / dist;
      const float sin_r = b.radius / dist;
      const float cos_r = std::sqrt(std::max(0.f, 1 - sin_r * sin_r));
      // cos(half + r) = cos_half cos_r - sin_half sin_r
      if (cos_c >= t.cos_half * cos_r - t.sin_half * sin_r) cand.push_back(static_cast<int>(i));
    }
    for (int y = t.y0; y < t.y1; ++y) {
      float* rad_row = out.radiance.ptr<float>(y);
      uint16_t* id_row = out.ids.ptr<uint16_t>(y);
      for (int x = t.x0; x < t.x1; ++x) {
        const int pix = y * W + x;
        const Eigen::Vector3f dc = dirs_[pix];
        const Eigen::Vector3f d = Rwc * dc;
        // Module walls: exit of the box [0, L] x [-hw, hw] x [-hh, hh].
        float t_best = kInf;
        int face = 0;
        if (d.x() > 1e-9f) {
          t_best = (L - o.x()) / d.x();
          face = 5;
        } else if (d.x() < -1e-9f) {
          t_best = -o.x() / d.x();
          face = 4;
        }
        if (d.y() > 1e-9f) {
          const float tt = (hw - o.y()) / d.y();
          if (tt < t_best) t_best = tt, face = 0;
        } else if (d.y() < -1e-9f) {
          const float tt = (-hw - o.y()) / d.y();
          if (tt < t_best) t_best = tt, face = 1;
        }
        if (d.z() > 1e-9f) {
          const float tt = (hh - o.z()) / d.z();
          if (tt < t_best) t_best = tt, face = 2;
        } else if (d.z() < -1e-9f) {
          const float tt = (-hh - o.z()) / d.z();
          if (tt < t_best) t_best = tt, face = 3;
        }
        int hit_box = -1, hit_axis = 0;
        Eigen::Vector3f hit_dl;
        for (int bi : cand) {
          const WorldBox& b = boxes[bi];
          const Eigen::Vector3f dl = b.Rt * d;
          float tn = -kInf, tf = kInf;
          int axis = 0;
          bool miss = false;
          for (int a = 0; a < 3; ++a) {
            if (std::abs(dl[a]) < 1e-12f) {
              if (std::abs(b.o[a]) > b.half[a]) {
                miss = true;
                break;
              }
              continue;
            }
            const float inv = 1.f / dl[a];
            float t0 = (-b.half[a] - b.o[a]) * inv, t1 = (b.half[a] - b.o[a]) * inv;
            if (t0 > t1) std::swap(t0, t1);
            if (t0 > tn) tn = t0, axis = a;
            tf = std::min(tf, t1);
            if (tn > tf) {
              miss = true;
              break;
            }
          }
          if (miss || tf <= 0 || tn <= 1e-4f) continue;
          if (last_pixel[b.id] != pix) {
            last_pixel[b.id] = pix;
            ++out.unoccluded[b.id];
          }
          if (tn < t_best) {
            t_best = tn;
            hit_box = bi;
            hit_axis = axis;
            hit_dl = dl;
          }
        }
        // Shade the hit.
        const Eigen::Vector3f p = o + t_best * d;
        Eigen::Vector3f n;
        const Texture* tex = nullptr;
        float u = 0, v = 0, texel = 0.002f;
        bool emissive = false;
        int id = 0;
        if (hit_box < 0) {
          const WallFace& f = world_.walls[face];
          const Eigen::Vector3f rel = p - f.origin.cast<float>();
          const float s = rel.dot(f.ex.cast<float>()), r = rel.dot(f.ey.cast<float>());
          const int np = static_cast<int>(f.panel_textures.size());
          const float pw = static_cast<float>(f.panel_width);
          const int panel = std::clamp(static_cast<int>(s / pw), 0, np - 1);
          tex = &world_.textures[f.panel_textures[panel]];
          u = (s - panel * pw) / pw;
          v = r / static_cast<float>(f.height);
          texel = pw / tex->width();
          n = -f.ez.cast<float>();
        } else {
          const WorldBox& b = boxes[hit_box];
          const Eigen::Vector3f q = b.o + t_best * hit_dl;
          id = b.id;
          const float sgn = hit_dl[hit_axis] > 0 ? -1.f : 1.f;  // outward normal sign
          n = sgn * b.R.col(hit_axis);
          float ext;
          if (hit_axis == 2) {
            tex = sgn < 0 ? b.front : b.side;
            emissive = sgn < 0 && b.emissive;
            u = (q.x() + b.half.x()) / (2 * b.half.x());
            v = (q.y() + b.half.y()) / (2 * b.half.y());
            ext = 2 * b.half.x();
          } else if (hit_axis == 0) {
            tex = b.side;
            u = (q.z() + b.half.z()) / (2 * b.half.z());
            v = (q.y() + b.half.y()) / (2 * b.half.y());
            ext = std::max(2 * b.half.z(), 2 * b.half.y());
          } else {
            tex = b.side;
            u = (q.x() + b.half.x()) / (2 * b.half.x());
            v = (q.z() + b.half.z()) / (2 * b.half.z());
            ext = std::max(2 * b.half.x(), 2 * b.half.z());
          }
          // Front faces: texels along x (exact for any aspect ratio); sides: the longer side.
          texel = !tex            ? 0.002f
                  : hit_axis == 2 ? ext / tex->width()
                                  : ext / std::max(tex->width(), tex->height());
        }
        const float cos_i = std::max(0.25f, std::abs(n.dot(d)));
        const float footprint = t_best * pixel_angle_[pix] / cos_i;
        const float lod = std::log2(std::max(footprint / texel, 1e-6f));
        const float albedo = tex ? tex->sample(u, v, lod) : 128.f;
        float value;
        if (emissive) {
          value = albedo * 1.05f;
        } else {
          float e = ambient;
          for (const PointLight& l : lights) {
            const Eigen::Vector3f lv = l.p - p;
            const float d2 = lv.squaredNorm();
            const float ndl = n.dot(lv);
            if (ndl <= 0) continue;
            e += l.strength * ndl / std::sqrt(d2) / (1 + d2 * inv_f2);
          }
          value = albedo * e;
        }
        value *= gain * std::max(0.2f, 1 + grad.dot(p - centre));
        const float c2 = dc.z() * dc.z();
        value *= 1 - vig * (1 - c2 * c2);
        rad_row[x] = value;
        id_row[x] = static_cast<uint16_t>(id);
        if (id > 0) ++out.visible[id];
      }
    }
  }
  return out;
}

cv::Mat applySensorNoise(const cv::Mat& radiance, double read_sigma, uint64_t seed) {
  cv::Mat noise(radiance.size(), CV_32F);
  cv::RNG rng(seed ? seed : 1);
  rng.fill(noise, cv::RNG::NORMAL, 0.0, 1.0);
  cv::Mat out(radiance.size(), CV_8U);
  const float rs2 = static_cast<float>(read_sigma * read_sigma);
  for (int y = 0; y < radiance.rows; ++y) {
    const float* r = radiance.ptr<float>(y);
    const float* nz = noise.ptr<float>(y);
    uint8_t* o = out.ptr<uint8_t>(y);
    for (int x = 0; x < radiance.cols; ++x) {
      const float v = std::max(0.f, r[x]);
      const float sigma = std::sqrt(rs2 + 0.04f * v);  // shot noise grows with the signal
      o[x] = cv::saturate_cast<uint8_t>(v + sigma * nz[x]);
    }
  }
  return out;
}

Camera rectifiedCamera(const Camera& raw) {
  Camera c = raw.pinhole();
  c.height = static_cast<int>(std::lround(raw.height * 880.0 / 960.0));
  c.cx = 0.5 * (c.width - 1);
  c.cy = 0.5 * (c.height - 1);
  return c;
}

Rectifier::Rectifier(const Camera& raw, const Camera& rectified) : raw_(raw), rect_(rectified) {
  map_x_.create(rect_.height, rect_.width, CV_32F);
  map_y_.create(rect_.height, rect_.width, CV_32F);
  for (int y = 0; y < rect_.height; ++y)
    for (int x = 0; x < rect_.width; ++x) {
      const Eigen::Vector2d n = rect_.pixelToNormalized({x, y});
      const Eigen::Vector2d p = raw_.normalizedToPixel(n);
      map_x_.at<float>(y, x) = static_cast<float>(p.x());
      map_y_.at<float>(y, x) = static_cast<float>(p.y());
    }
}

cv::Mat Rectifier::rectifyImage(const cv::Mat& raw_image) const {
  cv::Mat out;
  cv::remap(raw_image, out, map_x_, map_y_, cv::INTER_LINEAR, cv::BORDER_REPLICATE);
  return out;
}

cv::Mat Rectifier::rectifyIds(const cv::Mat& raw_ids) const {
  cv::Mat out;
  cv::remap(raw_ids, out, map_x_, map_y_, cv::INTER_NEAREST, cv::BORDER_REPLICATE);
  return out;
}

}  // namespace semloc
