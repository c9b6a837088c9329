#include "semloc/estimators/weighted_absolute_pose.h"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "semloc/estimators/ransac_bound.h"
#include "semloc/util/error.h"
#include "semloc/util/random.h"

namespace semloc {

void WeightedPoseOptions::Check() const {
  require(max_movable_share > 0 && max_movable_share <= 1,
          "weighted pose: max_movable_share must be in (0, 1]");
}

std::vector<int> prosacSchedule(int n_points, int sample_size, int total_samples) {
  const int N = n_points, m = sample_size;
  std::vector<int> schedule(std::max(N + 1, 0), 0);
  if (N < m) return schedule;
  double T = total_samples;  // T_m = T_N * prod_{i<m} (m - i) / (N - i)
  for (int i = 0; i < m; ++i) T *= static_cast<double>(m - i) / (N - i);
  double t_prime = 1;
  schedule[m] = 1;
  for (int n = m; n < N; ++n) {
    const double next = T * (n + 1) / (n + 1 - m);
    t_prime += std::ceil(next - T);
    T = next;
    schedule[n + 1] = static_cast<int>(std::min(t_prime, 2e9));
  }
  return schedule;
}

namespace {

struct Scored {
  double score = 0;
  int inliers = 0, movable = 0;
};

Scored scoreHypothesis(const Camera& camera, const Rigid3& T,
                       const std::vector<Eigen::Vector2d>& px,
                       const std::vector<Eigen::Vector3d>& X, const WeightedCorrespondences& w,
                       double thr, std::vector<char>* inliers) {
  Scored s;
  if (inliers) inliers->assign(px.size(), 0);
  for (size_t i = 0; i < px.size(); ++i) {
    if (!(reprojectionErrorPx(camera, T, X[i], px[i]) < thr)) continue;
    s.score += w.weights[i];
    ++s.inliers;
    s.movable += !w.movable.empty() && w.movable[i];
    if (inliers) (*inliers)[i] = 1;
  }
  return s;
}

double movableShare(const Scored& s) {
  return s.inliers ? static_cast<double>(s.movable) / s.inliers : 0.0;
}

bool uniformTrust(const WeightedCorrespondences& w) {
  const bool any_movable =
      std::any_of(w.movable.begin(), w.movable.end(), [](char c) { return c; });
  return !any_movable && equalWeights(w.weights);
}

}  // namespace

bool equalWeights(const std::vector<double>& weights) {
  return std::adjacent_find(weights.begin(), weights.end(), std::not_equal_to<>()) == weights.end();
}

std::vector<size_t> trustOrder(const std::vector<double>& weights) {
  std::vector<size_t> order(weights.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(),
                   [&](size_t a, size_t b) { return weights[a] > weights[b]; });
  return order;
}

void drawProsacSample(Random& rng, const std::vector<size_t>& order,
                      const std::vector<int>& schedule, int t, int m, size_t* idx) {
  const int N = static_cast<int>(order.size());
  int n = m;
  while (n < N && schedule[n] < t) ++n;
  const bool progressive = schedule[n] >= t;
  int k = 0;
  if (progressive) idx[k++] = order[n - 1];
  const int pool = progressive ? n - 1 : N;
  while (k < m) {
    const size_t cand = order[rng.below(pool)];
    bool fresh = true;
    for (int j = 0; j < k; ++j) fresh = fresh && idx[j] != cand;
    if (fresh) idx[k++] = cand;
  }
}

WeightedPoseResult estimateAbsolutePoseWeighted(const std::vector<Eigen::Vector2d>& pixels,
                                                const std::vector<Eigen::Vector3d>& points_world,
                                                const WeightedCorrespondences& trust,
                                                const Camera& camera,
                                                const AbsolutePoseOptions& options,
                                                const WeightedPoseOptions& weighted) {
  options.Check();
  weighted.Check();
  const size_t n = pixels.size();
  require(points_world.size() == n && trust.weights.size() == n,
          "weighted pose: pixel, point and weight lists differ in size");
  require(trust.movable.empty() || trust.movable.size() == n,
          "weighted pose: movable marks and pixels differ in size");
  for (const double w : trust.weights)
    require(w > 0 && std::isfinite(w), "weighted pose: every weight must be > 0");
  WeightedPoseResult out;
  if (uniformTrust(trust)) {
    out.pose = estimateAbsolutePose(pixels, points_world, camera, options);
    out.score = out.pose.num_inliers * (n ? trust.weights[0] : 0.0);
    return out;
  }
  AbsolutePoseResult& best = out.pose;
  best.inliers.assign(n, 0);
  if (n < 4) return out;
  std::vector<Eigen::Vector2d> normalized(n);
  for (size_t i = 0; i < n; ++i) normalized[i] = camera.pixelToNormalized(pixels[i]);
  const std::vector<size_t> order = trustOrder(trust.weights);
  const std::vector<int> schedule = prosacSchedule(static_cast<int>(n), 4, options.max_iterations);

  Random rng(options.seed);
  Scored best_score;
  int needed = options.max_iterations;
  for (int it = 0; it < options.max_iterations && it < needed; ++it) {
    best.iterations = it + 1;
    size_t idx[4];
    drawProsacSample(rng, order, schedule, it + 1, 4, idx);
    Rigid3 T;
    if (!poseFromSample(normalized, pixels, points_world, idx, camera, options.inlier_px, T))
      continue;
    const Scored s =
        scoreHypothesis(camera, T, pixels, points_world, trust, options.inlier_px, nullptr);
    if (mostlyMovable(movableShare(s), weighted.max_movable_share)) {
      ++out.rejected;
      continue;
    }
    if (s.score > best_score.score ||
        (s.score == best_score.score && s.inliers > best_score.inliers)) {
      best_score = s;
      best.T_cam_world = T;
      needed = ransacSamplesNeeded(static_cast<double>(s.inliers) / n, 4, options.confidence,
                                   options.max_iterations);
    }
  }
  if (best_score.inliers < 4) return out;
  best.num_inliers = best_score.inliers;
  scoreHypothesis(camera, best.T_cam_world, pixels, points_world, trust, options.inlier_px,
                  &best.inliers);
  if (options.refine) refineOnInliers(pixels, points_world, camera, options, best);
  const Scored final_score = scoreHypothesis(camera, best.T_cam_world, pixels, points_world, trust,
                                             options.inlier_px, &best.inliers);
  best.num_inliers = final_score.inliers;
  out.score = final_score.score;
  out.movable_share = movableShare(final_score);
  if (best.num_inliers < 4 || mostlyMovable(out.movable_share, weighted.max_movable_share)) {
    best.num_inliers = 0;
    best.inliers.assign(n, 0);
    return out;
  }
  best.rms_px = inlierRmsPx(pixels, points_world, camera, best);
  best.success = true;
  return out;
}

}  // namespace semloc
