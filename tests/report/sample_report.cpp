#include "report/sample_report.h"

#include <cmath>
#include <opencv2/imgproc.hpp>

#include "semloc/report/figures.h"
#include "semloc/util/random.h"

namespace semloc::test {

namespace {

Rigid3 poseAt(double t) {
  // Moving along the module (x) while turning about the world's z axis by more than a full turn,
  // so that the yaw crosses +-180 deg and must be unwrapped.
  const double yaw = -2.5 + 0.6 * t;
  // Optical axis (camera +z) horizontal at heading `yaw`; camera y points down (-z world).
  Eigen::Matrix3d R;
  const Eigen::Vector3d z(std::cos(yaw), std::sin(yaw), 0);
  const Eigen::Vector3d y(0, 0, -1);
  R.col(0) = y.cross(z);
  R.col(1) = y;
  R.col(2) = z;
  Rigid3 T = Rigid3::Identity();
  T.linear() = R;
  T.translation() = Eigen::Vector3d(1.0 + 0.6 * t, 0.3 * std::sin(0.5 * t), 0.1 * std::cos(t));
  return T;
}

}  // namespace

HtmlReport sampleReport(uint64_t seed, bool full) {
  Random rng(seed);
  const std::vector<std::string> modes =
      full
          ? std::vector<std::string>{"baseline", "semantic", "semantic-fallback", "exclude-movable"}
          : std::vector<std::string>{"baseline", "semantic"};
  const std::vector<std::string> sequences =
      full ? std::vector<std::string>{"td_yaw", "iva_kibo_trans", "iva_kibo_rot", "bsharp_iss",
                                      "ff_return_journey_forward"}
           : std::vector<std::string>{"td_yaw", "iva_kibo_rot"};

  ModeErrors position, rotation;
  for (size_t m = 0; m < modes.size(); ++m) {
    ErrorSamples& p = position[modes[m]];
    ErrorSamples& r = rotation[modes[m]];
    const double scale = m == 0 ? 0.25 : 0.08;
    for (int i = 0; i < 40; ++i) {
      if (rng.uniform01() < (m == 0 ? 0.2 : 0.05)) {
        ++p.failures;
        ++r.failures;
        continue;
      }
      p.errors.push_back(std::abs(rng.normal()) * scale);
      r.errors.push_back(std::abs(rng.normal()) * scale * 12);
    }
  }

  Trajectory gt, estimate;
  for (int i = 0; i < 60; ++i) {
    const double t = 0.2 * i;
    const int64_t ns = 1561133532000000000ll + static_cast<int64_t>(t * 1e9);
    gt.push_back({ns, poseAt(t)});
    if (i % 7 == 3) continue;  // not localized
    Rigid3 e = poseAt(t + 0.02 * rng.normal());
    e.translation() += Eigen::Vector3d(rng.normal(), rng.normal(), rng.normal()) * 0.03;
    estimate.push_back({ns, e});
  }

  Table table;
  table.title = "Success rate";
  table.columns = modes;
  std::map<std::string, std::vector<double>> rates;
  for (const auto& s : sequences) {
    std::vector<double> row;
    for (size_t m = 0; m < modes.size(); ++m)
      row.push_back(m == 0 ? 0.55 + 0.1 * rng.uniform01() : 0.8 + 0.15 * rng.uniform01());
    table.addRow(s, row, 3);
  }
  table.markBest(/*lower_is_better=*/false);

  HtmlReport report("semloc sample report");
  report.addInput("dataset", "synthetic ISS module, seed 7, generator 1");
  report.addInput("detections", "simulated detector (detections.json)");
  report.addInput("extractor", "surf");
  report.addInput("command", "semloc demo --quick --out <dir> & 'quoted'");
  report.addSection("Localization");
  report.addParagraph("Made-up numbers for a look at the layout: <b>not</b> results.");
  report.addTable(table);
  report.addSvg(positionErrorCdf(position), "CDF of the position error per mode.");
  report.addSvg(rotationErrorCdf(rotation), "CDF of the rotation error per mode.");
  report.addSvg(trajectoryFigure(gt, estimate, "semantic", "td_yaw, semantic"),
                "Camera position and yaw against time.");
  report.addSvg(successRateFigure(table), "Success rate per sequence and mode.");
  if (full) {
    ModeErrors heading, relrot;
    for (const char* m : {"baseline", "pre", "post"}) {
      for (int i = 0; i < 30; ++i) {
        heading[m].errors.push_back(std::abs(rng.normal()) * 8);
        relrot[m].errors.push_back(std::abs(rng.normal()) * 2);
      }
      heading[m].failures = 3;
    }
    report.addSection("Relative pose");
    report.addSvg(headingErrorCdf(heading), "CDF of the translation-heading error per mode.");
    report.addSvg(relativeRotationErrorCdf(relrot), "CDF of the rotation error per mode.");
  }

  // A match figure from a made-up pair of images.
  MatchFigureInput in;
  in.title = "td_yaw frame 12 -> map frame 40 (semantic)";
  in.query_gray = cv::Mat(240, 320, CV_8UC1);
  in.map_gray = cv::Mat(240, 320, CV_8UC1);
  for (int r = 0; r < in.query_gray.rows; ++r)
    for (int c = 0; c < in.query_gray.cols; ++c)
      in.query_gray.at<uint8_t>(r, c) = static_cast<uint8_t>(40 + rng.uniformIndex(160));
  cv::GaussianBlur(in.query_gray, in.query_gray, cv::Size(9, 9), 3);
  cv::flip(in.query_gray, in.map_gray, 1);
  in.query_detections = {{1, 0.9f, cv::Rect2f(30, 40, 100, 80)},
                         {6, 0.8f, cv::Rect2f(170, 120, 110, 90)}};
  in.map_detections = {{1, 0.9f, cv::Rect2f(40, 50, 100, 80)}};
  for (int i = 0; i < 24; ++i) {
    const float x = 40 + static_cast<float>(rng.uniform01() * 240);
    const float y = 40 + static_cast<float>(rng.uniform01() * 160);
    in.query_keypoints.emplace_back(cv::Point2f(x, y), 5.f);
    in.map_keypoints.emplace_back(cv::Point2f(319 - x, y + 3), 5.f);
    in.matches.emplace_back(i, i, 0.f);
    in.inliers.push_back(i % 4 != 0);
  }
  in.max_width = 560;
  report.addImage(matchFigure(in), "Query (left) and its best map frame (right).");
  return report;
}

}  // namespace semloc::test
