#pragma once

#include <limits>
#include <map>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "semloc/io/trajectory.h"
#include "semloc/report/table.h"
#include "semloc/semantic/classes.h"
#include "semloc/semantic/detections.h"

namespace semloc {

// The report's figures, from plain inputs (numbers and trajectories, not files). The SVG
// functions return SVG text (see svg_plot.h); the match figure returns a BGR image.

// Errors of one mode over all frames of a run: `errors` for the frames that have an estimate
// (non-finite entries count as failures too), `failures` for the frames without one. A failure
// is an error of +inf: the CDF is over all frames, so with failures it never reaches 1.
struct ErrorSamples {
  std::vector<double> errors;
  size_t failures = 0;
};
using ModeErrors = std::map<std::string, ErrorSamples>;  // mode -> samples

// An empirical CDF as a step series: x = the sorted finite errors, y[i] = (i + 1) / N with
// N = all frames (finite errors + non-finite ones + failures). Equal errors collapse into one
// point (the highest level). Empty when N = 0.
struct Cdf {
  std::vector<double> x;
  std::vector<double> y;
  size_t total = 0;
};
Cdf empiricalCdf(const ErrorSamples& samples);
// The CDF's value at `error`: the share of all frames with an error <= `error`.
double cdfAt(const ErrorSamples& samples, double error);

struct CdfFigureOptions {
  std::string title;
  std::string x_label;
  double threshold = std::numeric_limits<double>::quiet_NaN();  // dashed line; NaN = none
  std::string threshold_label;
  bool log_x = false;
  double x_max = std::numeric_limits<double>::quiet_NaN();  // NaN = from the data
  int width = 560;
  int height = 360;
};
// One CDF curve per mode (step lines, fixed mode colours, legend in the mode order); y is the
// share of frames from 0 to 1, the legend entry states each mode's frame count.
std::string errorCdfFigure(const ModeErrors& by_mode, const CdfFigureOptions& options);

// The localization figures: CDF of position error (m, threshold 0.3 m) and of rotation error
// (deg, threshold 5 deg) per mode.
std::string positionErrorCdf(const ModeErrors& by_mode, const std::string& title = "");
std::string rotationErrorCdf(const ModeErrors& by_mode, const std::string& title = "");
// The relative-pose figures: CDF of the translation-heading error and of the rotation error (deg)
// per mode (baseline, pre, post).
std::string headingErrorCdf(const ModeErrors& by_mode, const std::string& title = "");
std::string relativeRotationErrorCdf(const ModeErrors& by_mode, const std::string& title = "");

// Camera yaw about the world's vertical axis (z up): the heading of the optical axis (camera +z)
// projected on the world x-y plane, atan2(d_y, d_x), in degrees; NaN when the axis is vertical.
double cameraYawDeg(const Rigid3& T_world_cam);
// Unwraps a sequence of angles in degrees: adds multiples of 360 so that consecutive finite
// values differ by at most 180 (NaN entries are kept and skipped).
std::vector<double> unwrapDeg(const std::vector<double>& angles_deg);
// The unwrapped yaw of every pose of a trajectory (in its order).
std::vector<double> trajectoryYawDeg(const Trajectory& trajectory);
// `yaw_deg` moved by a multiple of 360 to lie within 180 of `reference_deg`.
double wrapNear(double yaw_deg, double reference_deg);

// Camera position x, y, z (m) and yaw (deg) against time (s from the first ground-truth stamp):
// ground truth as a line, the estimate (only its localized frames) as markers in the mode's
// colour, its yaw unwrapped onto the ground truth's branch. Four panels in a 2 x 2 grid. An
// empty ground truth takes the time origin from the estimate.
std::string trajectoryFigure(const Trajectory& groundtruth, const Trajectory& estimate,
                             const std::string& mode, const std::string& title = "");

// Success rate per sequence and mode as grouped bars (y from 0 to 1).
// `rates[mode]` has one value per sequence (NaN = not run).
std::string successRateFigure(const std::vector<std::string>& sequences,
                              const std::map<std::string, std::vector<double>>& rates,
                              const std::string& title = "Success rate (0.3 m, 5 deg)");
// The same from a results table: rows = sequences, columns = modes (a table with column groups
// uses the columns of `group` only; "" = all columns).
std::string successRateFigure(const Table& table, const std::string& group = "",
                              const std::string& title = "");

// A match visualization for the report: the query (left) and its best map frame (right) side by
// side with their boxes in class colours, inlier matches green and outliers red (drawMatches),
// under a title bar with `title` and the match counts, downscaled to at most `max_width` pixels
// wide (0 = no limit).
struct MatchFigureInput {
  std::string title;
  cv::Mat query_gray;
  std::vector<cv::KeyPoint> query_keypoints;
  std::vector<Detection> query_detections;
  cv::Mat map_gray;
  std::vector<cv::KeyPoint> map_keypoints;
  std::vector<Detection> map_detections;
  std::vector<cv::DMatch> matches;  // queryIdx -> query, trainIdx -> map frame
  std::vector<char> inliers;        // per match; empty = all inliers
  ClassSet classes = ClassSet::defaultIss();
  int max_width = 1280;
};
// Throws OptionError on an empty image, an inlier mask of the wrong size or a match index out
// of range.
cv::Mat matchFigure(const MatchFigureInput& input);

}  // namespace semloc
