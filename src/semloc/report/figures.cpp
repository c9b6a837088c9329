#include "semloc/report/figures.h"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>

#include "semloc/report/draw_matches.h"
#include "semloc/report/svg_plot.h"
#include "semloc/util/error.h"

namespace semloc {

namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kRadToDeg = 180.0 / 3.14159265358979323846;
}  // namespace

Cdf empiricalCdf(const ErrorSamples& samples) {
  Cdf c;
  std::vector<double> finite;
  finite.reserve(samples.errors.size());
  for (double e : samples.errors)
    if (std::isfinite(e)) finite.push_back(e);
  c.total = samples.errors.size() + samples.failures;
  if (c.total == 0) return c;
  std::sort(finite.begin(), finite.end());
  const double n = static_cast<double>(c.total);
  for (size_t i = 0; i < finite.size(); ++i) {
    const double y = static_cast<double>(i + 1) / n;
    if (!c.x.empty() && c.x.back() == finite[i]) {
      c.y.back() = y;
    } else {
      c.x.push_back(finite[i]);
      c.y.push_back(y);
    }
  }
  return c;
}

double cdfAt(const ErrorSamples& samples, double error) {
  const size_t total = samples.errors.size() + samples.failures;
  if (total == 0) return kNaN;
  size_t below = 0;
  for (double e : samples.errors)
    if (std::isfinite(e) && e <= error) ++below;
  return static_cast<double>(below) / static_cast<double>(total);
}

std::string errorCdfFigure(const ModeErrors& by_mode, const CdfFigureOptions& options) {
  LinePlot p;
  p.title = options.title;
  p.x_label = options.x_label;
  p.y_label = "share of frames";
  p.width = options.width;
  p.height = options.height;
  p.log_x = options.log_x;
  p.y_min = 0;
  p.y_max = 1;
  p.x_max = options.x_max;
  if (!options.log_x) p.x_min = 0;
  if (std::isfinite(options.threshold))
    p.vlines.push_back({options.threshold, options.threshold_label});
  std::vector<std::pair<std::string, const ErrorSamples*>> modes;
  for (const auto& [mode, samples] : by_mode) modes.emplace_back(mode, &samples);
  std::stable_sort(modes.begin(), modes.end(), [](const auto& a, const auto& b) {
    return seriesRank(a.first) < seriesRank(b.first);
  });
  for (const auto& [mode, samples] : modes) {
    const Cdf c = empiricalCdf(*samples);
    PlotSeries s;
    s.name = mode;
    s.color = seriesColor(mode);
    s.style = SeriesStyle::kStep;
    s.extend_right = true;
    // Start at 0 at the left edge (on a log axis x = 0 is drawn at the edge) so that the first
    // step is visible.
    if (!c.x.empty()) {
      s.x.push_back(0.0);
      s.y.push_back(0.0);
    }
    s.x.insert(s.x.end(), c.x.begin(), c.x.end());
    s.y.insert(s.y.end(), c.y.begin(), c.y.end());
    // The legend names the mode and its frame count; the colour stays the mode's.
    s.name = mode + " (" + std::to_string(c.total) + " frames)";
    p.series.push_back(std::move(s));
  }
  return renderLinePlot(p);
}

std::string positionErrorCdf(const ModeErrors& by_mode, const std::string& title) {
  CdfFigureOptions o;
  o.title = title.empty() ? "Position error (APE)" : title;
  o.x_label = "position error (m)";
  o.threshold = 0.3;
  o.threshold_label = "0.3 m";
  o.log_x = true;  // errors span millimetres (localized) to metres (wrong)
  return errorCdfFigure(by_mode, o);
}

std::string rotationErrorCdf(const ModeErrors& by_mode, const std::string& title) {
  CdfFigureOptions o;
  o.title = title.empty() ? "Rotation error (ARE)" : title;
  o.x_label = "rotation error (deg)";
  o.threshold = 5;
  o.threshold_label = "5 deg";
  o.log_x = true;
  return errorCdfFigure(by_mode, o);
}

std::string headingErrorCdf(const ModeErrors& by_mode, const std::string& title) {
  CdfFigureOptions o;
  o.title = title.empty() ? "Translation-heading error (relative pose)" : title;
  o.x_label = "heading error (deg)";
  return errorCdfFigure(by_mode, o);
}

std::string relativeRotationErrorCdf(const ModeErrors& by_mode, const std::string& title) {
  CdfFigureOptions o;
  o.title = title.empty() ? "Rotation error (relative pose)" : title;
  o.x_label = "rotation error (deg)";
  return errorCdfFigure(by_mode, o);
}

double cameraYawDeg(const Rigid3& T_world_cam) {
  const Eigen::Vector3d d = T_world_cam.linear() * Eigen::Vector3d::UnitZ();
  if (std::hypot(d.x(), d.y()) < 1e-9) return kNaN;
  return std::atan2(d.y(), d.x()) * kRadToDeg;
}

double wrapNear(double yaw_deg, double reference_deg) {
  if (!std::isfinite(yaw_deg) || !std::isfinite(reference_deg)) return yaw_deg;
  return yaw_deg - 360.0 * std::round((yaw_deg - reference_deg) / 360.0);
}

std::vector<double> unwrapDeg(const std::vector<double>& angles_deg) {
  std::vector<double> out(angles_deg.size(), kNaN);
  double prev = kNaN;
  for (size_t i = 0; i < angles_deg.size(); ++i) {
    const double a = angles_deg[i];
    if (!std::isfinite(a)) continue;
    out[i] = std::isfinite(prev) ? wrapNear(a, prev) : a;
    prev = out[i];
  }
  return out;
}

std::vector<double> trajectoryYawDeg(const Trajectory& trajectory) {
  std::vector<double> yaw;
  yaw.reserve(trajectory.size());
  for (const auto& p : trajectory) yaw.push_back(cameraYawDeg(p.T_world_cam));
  return unwrapDeg(yaw);
}

namespace {

// The ground truth's unwrapped yaw at time t (linear interpolation between the neighbouring
// stamps; the nearest end outside).
double yawAt(const std::vector<double>& t, const std::vector<double>& yaw, double at) {
  if (t.empty()) return kNaN;
  const auto it = std::lower_bound(t.begin(), t.end(), at);
  if (it == t.begin()) return yaw.front();
  if (it == t.end()) return yaw.back();
  const size_t i = static_cast<size_t>(it - t.begin());
  const double t0 = t[i - 1], t1 = t[i];
  const double y0 = yaw[i - 1], y1 = yaw[i];
  if (!std::isfinite(y0)) return y1;
  if (!std::isfinite(y1)) return y0;
  const double w = t1 > t0 ? (at - t0) / (t1 - t0) : 0.0;
  return y0 + w * (y1 - y0);
}

}  // namespace

std::string trajectoryFigure(const Trajectory& groundtruth, const Trajectory& estimate,
                             const std::string& mode, const std::string& title) {
  Trajectory gt = groundtruth;
  std::stable_sort(gt.begin(), gt.end(),
                   [](const auto& a, const auto& b) { return a.timestamp_ns < b.timestamp_ns; });
  Trajectory est = estimate;
  std::stable_sort(est.begin(), est.end(),
                   [](const auto& a, const auto& b) { return a.timestamp_ns < b.timestamp_ns; });
  const int64_t t0 =
      !gt.empty() ? gt.front().timestamp_ns : (!est.empty() ? est.front().timestamp_ns : 0);
  auto seconds = [t0](int64_t ns) { return static_cast<double>(ns - t0) * 1e-9; };

  std::vector<double> gt_t, est_t;
  for (const auto& p : gt) gt_t.push_back(seconds(p.timestamp_ns));
  for (const auto& p : est) est_t.push_back(seconds(p.timestamp_ns));
  const std::vector<double> gt_yaw = trajectoryYawDeg(gt);
  std::vector<double> est_yaw;
  for (size_t i = 0; i < est.size(); ++i) {
    const double y = cameraYawDeg(est[i].T_world_cam);
    est_yaw.push_back(gt.empty() ? y : wrapNear(y, yawAt(gt_t, gt_yaw, est_t[i])));
  }
  if (gt.empty()) est_yaw = unwrapDeg(est_yaw);

  const char* names[4] = {"x (m)", "y (m)", "z (m)", "yaw (deg)"};
  std::vector<LinePlot> panels;
  for (int k = 0; k < 4; ++k) {
    LinePlot p;
    p.title = std::string(k == 3 ? "camera yaw about world z" : "camera position ") +
              (k < 3 ? std::string(1, static_cast<char>('x' + k)) : std::string());
    p.x_label = "time (s)";
    p.y_label = names[k];
    p.width = 470;
    p.height = 300;
    PlotSeries g;
    g.name = "ground truth";
    g.style = SeriesStyle::kLine;
    g.line_width = 1.5;
    PlotSeries e;
    e.name = mode + " (" + std::to_string(est.size()) + " localized)";
    e.color = seriesColor(mode);
    e.style = SeriesStyle::kMarkers;
    for (size_t i = 0; i < gt.size(); ++i) {
      g.x.push_back(gt_t[i]);
      g.y.push_back(k < 3 ? gt[i].T_world_cam.translation()[k] : gt_yaw[i]);
    }
    for (size_t i = 0; i < est.size(); ++i) {
      e.x.push_back(est_t[i]);
      e.y.push_back(k < 3 ? est[i].T_world_cam.translation()[k] : est_yaw[i]);
    }
    p.series.push_back(std::move(g));
    p.series.push_back(std::move(e));
    panels.push_back(std::move(p));
  }
  return renderPanels(panels, 2, title.empty() ? "Trajectory, " + mode : title);
}

std::string successRateFigure(const std::vector<std::string>& sequences,
                              const std::map<std::string, std::vector<double>>& rates,
                              const std::string& title) {
  BarChart c;
  c.title = title;
  c.y_label = "success rate";
  c.categories = sequences;
  c.y_min = 0;
  c.y_max = 1;
  std::vector<std::string> modes;
  for (const auto& [mode, v] : rates) modes.push_back(mode);
  std::stable_sort(modes.begin(), modes.end(), [](const std::string& a, const std::string& b) {
    return seriesRank(a) < seriesRank(b);
  });
  for (const auto& m : modes) {
    c.series.push_back(m);
    c.values.push_back(rates.at(m));
  }
  c.width = std::max(560, 90 + static_cast<int>(sequences.size() * (modes.size() * 16 + 30)));
  return renderBarChart(c);
}

std::string successRateFigure(const Table& table, const std::string& group,
                              const std::string& title) {
  std::map<std::string, std::vector<double>> rates;
  for (size_t c = 0; c < table.columns.size(); ++c) {
    const std::string g = table.groups.empty() ? std::string() : table.groups.at(c);
    if (!group.empty() && g != group) continue;
    auto& v = rates[table.columns[c]];
    for (const auto& row : table.cells) v.push_back(row.at(c).value);
  }
  return successRateFigure(
      table.row_names, rates,
      title.empty() ? (table.title.empty() ? "Success rate" : table.title) : title);
}

cv::Mat matchFigure(const MatchFigureInput& in) {
  require(!in.query_gray.empty() && !in.map_gray.empty(), "matchFigure: an image is empty");
  require(in.inliers.empty() || in.inliers.size() == in.matches.size(),
          "matchFigure: " + std::to_string(in.inliers.size()) + " inlier flags for " +
              std::to_string(in.matches.size()) + " matches");
  for (const auto& m : in.matches)
    require(m.queryIdx >= 0 && static_cast<size_t>(m.queryIdx) < in.query_keypoints.size() &&
                m.trainIdx >= 0 && static_cast<size_t>(m.trainIdx) < in.map_keypoints.size(),
            "matchFigure: a match refers to a keypoint out of range");
  auto gray = [](const cv::Mat& m) {
    if (m.channels() == 1) return m;
    cv::Mat g;
    cv::cvtColor(m, g, m.channels() == 4 ? cv::COLOR_BGRA2GRAY : cv::COLOR_BGR2GRAY);
    return g;
  };
  const cv::Mat body =
      drawMatches(gray(in.query_gray), in.query_keypoints, in.query_detections, gray(in.map_gray),
                  in.map_keypoints, in.map_detections, in.matches, in.inliers, in.classes);
  size_t n_in = 0;
  for (size_t i = 0; i < in.matches.size(); ++i) n_in += in.inliers.empty() || in.inliers[i];
  const size_t n_out = in.matches.size() - n_in;

  cv::Mat scaled = body;
  if (in.max_width > 0 && body.cols > in.max_width) {
    const double s = static_cast<double>(in.max_width) / body.cols;
    cv::resize(body, scaled, cv::Size(), s, s, cv::INTER_AREA);
  }
  const int bar = 30;
  cv::Mat out(scaled.rows + bar, scaled.cols, CV_8UC3, cv::Scalar(40, 40, 40));
  scaled.copyTo(out(cv::Rect(0, bar, scaled.cols, scaled.rows)));
  const double fs = 0.55;
  const std::string counts_in = std::to_string(n_in) + " inliers";
  const std::string counts_out = std::to_string(n_out) + " outliers";
  int base = 0;
  const cv::Size s_in = cv::getTextSize(counts_in, cv::FONT_HERSHEY_SIMPLEX, fs, 1, &base);
  const cv::Size s_out = cv::getTextSize(counts_out, cv::FONT_HERSHEY_SIMPLEX, fs, 1, &base);
  const int x_out = out.cols - 8 - s_out.width;
  const int x_in = x_out - 16 - s_in.width;
  // The title, shortened with "..." where it would run into the counts.
  std::string title = in.title;
  auto width = [&](const std::string& t) {
    return cv::getTextSize(t, cv::FONT_HERSHEY_SIMPLEX, fs, 1, &base).width;
  };
  if (8 + width(title) > x_in - 16) {
    while (!title.empty() && 8 + width(title + "...") > x_in - 16) title.pop_back();
    title += "...";
  }
  cv::putText(out, title, cv::Point(8, 20), cv::FONT_HERSHEY_SIMPLEX, fs, cv::Scalar(255, 255, 255),
              1, cv::LINE_AA);
  cv::putText(out, counts_in, cv::Point(x_in, 20), cv::FONT_HERSHEY_SIMPLEX, fs,
              cv::Scalar(0, 220, 0), 1, cv::LINE_AA);
  cv::putText(out, counts_out, cv::Point(x_out, 20), cv::FONT_HERSHEY_SIMPLEX, fs,
              cv::Scalar(60, 60, 240), 1, cv::LINE_AA);
  return out;
}

}  // namespace semloc
