#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

namespace semloc {

// Which five-point RANSAC estimateRelativePose runs: semloc's own (essential_ransac.h: the
// Groebner-basis solver, about ten times cheaper per sample than OpenCV's) or OpenCV's
// findEssentialMat(RANSAC), the peer it is measured against (both plain RANSAC with the same
// threshold, confidence and iteration bound; their random samples differ).
enum class FivePointRansac { kSemloc, kOpenCv };
const char* fivePointRansacName(FivePointRansac r);
FivePointRansac fivePointRansacFromName(const std::string& name);  // throws OptionError

struct RelativePoseOptions {
  double threshold_px = 1.0;    // RANSAC threshold in pixels (divided by the mean focal length)
  double confidence = 0.99999;  // as the SuperGlue evaluation
  int max_iterations = 10000;
  int min_matches = 5;    // fewer: no estimate
  int refine_rounds = 2;  // Sampson-error refinement of R, t on the inliers, then re-scoring
  // Pure rotation (no baseline) makes the five-point cheirality check fail: when fewer than
  // this share of the E inliers pass it, a rotation-only model is tried and taken when it
  // explains at least rotation_only_support of them (t is then zero, rotation_only true).
  double cheirality_min_share = 0.5;
  double rotation_only_support = 0.9;
  uint64_t seed = 0;  // the five-point RANSAC (semloc's) and the rotation-only RANSAC
  FivePointRansac ransac = FivePointRansac::kSemloc;

  void Check() const;
};

struct RelativePoseResult {
  bool success = false;
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();  // x1 = R x0 + t (camera 0 -> camera 1)
  Eigen::Vector3d t = Eigen::Vector3d::Zero();      // unit norm; zero when rotation_only
  bool rotation_only = false;                       // the pair was explained by a pure rotation
  Eigen::Matrix3d E = Eigen::Matrix3d::Zero();
  std::vector<char> inliers;  // per correspondence
  int num_inliers = 0;
  int ransac_iterations = 0;  // samples the five-point RANSAC drew (0: OpenCV's, not reported)
};

// Five-point essential matrix (Nister) in RANSAC on normalised undistorted coordinates
// (options.ransac: semloc's own, seeded by options.seed, or OpenCV's), the cheirality check to
// pick R, t, then `refine_rounds` rounds of Levenberg-Marquardt on the Sampson error of the
// inliers followed by re-scoring. x0[i] <-> x1[i]. Deterministic (OpenCV's RANSAC has a fixed
// seed).
RelativePoseResult estimateRelativePose(const std::vector<Eigen::Vector2d>& x0,
                                        const std::vector<Eigen::Vector2d>& x1, double mean_focal,
                                        const RelativePoseOptions& options);

// What estimateRelativePose does after its RANSAC, for an essential matrix and its inliers from
// any RANSAC (estimateRelativePoseWeighted's): the cheirality check to pick R, t (OpenCV's
// recoverPose on the inliers), the rotation-only model when too few inliers pass it, then the
// refinement rounds.
RelativePoseResult poseFromEssential(const std::vector<Eigen::Vector2d>& x0,
                                     const std::vector<Eigen::Vector2d>& x1,
                                     const Eigen::Matrix3d& E, const std::vector<char>& inliers,
                                     double mean_focal, const RelativePoseOptions& options);

// Sampson error (normalised units, not squared) of a correspondence under E.
double sampsonError(const Eigen::Matrix3d& E, const Eigen::Vector2d& x0, const Eigen::Vector2d& x1);

// Minimises the Sampson error of the given correspondences over R and unit t (LM); returns
// false when it did not improve.
bool refineRelativePose(const std::vector<Eigen::Vector2d>& x0,
                        const std::vector<Eigen::Vector2d>& x1, Eigen::Matrix3d& R,
                        Eigen::Vector3d& t, int iterations = 20);

}  // namespace semloc
