#include "semloc/map/keyframes.h"

#include <cmath>

#include "semloc/util/random.h"

namespace semloc {

namespace {

Rigid3 perturb(const Rigid3& T, double sigma_m, double sigma_rad, SplitMix64& rng) {
  // Three draws, last first: the order g++ gave the former Vector3d(normal(), normal(),
  // normal()), whose argument order C++ leaves unspecified (clang's differs).
  const auto draw3 = [&rng] {
    const double z = rng.normal(), y = rng.normal();
    return Eigen::Vector3d(rng.normal(), y, z);
  };
  const Eigen::Vector3d dt = draw3();
  const Eigen::Vector3d dr = draw3();
  Rigid3 out = T;
  out.translation() += sigma_m * dt;
  const Eigen::Vector3d w = sigma_rad * dr;
  if (w.norm() > 0)
    out.linear() = (T.linear() * Eigen::AngleAxisd(w.norm(), w.normalized()).toRotationMatrix());
  return out;
}

}  // namespace

std::vector<Rigid3> surveyPoses(const MapSequence& seq, double noise_cm, double noise_deg,
                                uint64_t seed) {
  SplitMix64 rng(seed ^ 0x5eed0001ull);
  std::vector<Rigid3> all;
  for (const auto& im : seq.images)
    all.push_back(noise_cm > 0 || noise_deg > 0
                      ? perturb(im.T_world_cam, noise_cm / 100.0, noise_deg * M_PI / 180.0, rng)
                      : im.T_world_cam);
  return all;
}

Keyframes selectKeyframes(const std::vector<Rigid3>& all, double min_b, double min_r) {
  Keyframes kf;
  for (size_t i = 0; i < all.size(); ++i) {
    if (!kf.image.empty() && (min_b > 0 || min_r > 0)) {
      // A threshold of 0 is unused; a frame is a keyframe once it passes any used one.
      const Rigid3& last = all[kf.image.back()];
      const double baseline = (all[i].translation() - last.translation()).norm();
      const double rot = rotationErrorDeg(all[i].linear(), last.linear());
      if (!((min_b > 0 && baseline >= min_b) || (min_r > 0 && rot >= min_r))) continue;
    }
    kf.image.push_back(static_cast<int>(i));
  }
  for (int k : kf.image) kf.T_world_cam.push_back(all[k]);
  return kf;
}

}  // namespace semloc
