#include "semloc/synth/contact_sheet.h"

#include <algorithm>
#include <opencv2/imgproc.hpp>

#include "semloc/io/dataset.h"
#include "semloc/io/image.h"
#include "semloc/util/error.h"

namespace semloc {

namespace fs = std::filesystem;

void ContactSheetOptions::Check() const {
  require(frames_per_sequence >= 1, "contact sheet: frames per sequence must be >= 1");
  require(tile_width >= 64 && tile_width <= 2000,
          "contact sheet: tile width must be in [64, 2000]");
  require(columns >= 1, "contact sheet: columns must be >= 1");
}

cv::Mat makeContactSheet(const fs::path& dataset_dir, const ContactSheetOptions& opt) {
  opt.Check();
  std::vector<fs::path> seqs;
  if (opt.sequences.empty()) {
    seqs = listSequences(dataset_dir);
    // The map first.
    std::stable_partition(seqs.begin(), seqs.end(),
                          [](const fs::path& p) { return p.filename() == "map_survey"; });
  } else {
    for (const auto& s : opt.sequences) seqs.push_back(dataset_dir / s);
  }
  std::vector<cv::Mat> tiles;
  for (const fs::path& dir : seqs) {
    SequenceReadOptions ro;
    ro.detections_file = opt.detections_file;
    const SequenceData seq = readSequence(dir, ro);
    const int n = static_cast<int>(seq.frames.size());
    const int k = opt.frames_per_sequence + (seq.name == "map_survey" ? 2 : 0);
    for (int i = 0; i < k && i < n; ++i) {
      const int f = static_cast<int>((i + 0.5) * n / k);
      const SequenceFrame& fr = seq.frames[std::min(f, n - 1)];
      const cv::Mat gray = loadGray(fr.image);
      cv::Mat bgr;
      cv::cvtColor(gray, bgr, cv::COLOR_GRAY2BGR);
      const double s = static_cast<double>(opt.tile_width) / gray.cols;
      cv::resize(bgr, bgr, cv::Size(), s, s, cv::INTER_AREA);
      // 5-bit gray levels: visually the same, and the sheet compresses to a small PNG.
      bgr.forEach<cv::Vec3b>([](cv::Vec3b& p, const int*) {
        for (int c = 0; c < 3; ++c) p[c] = static_cast<uint8_t>((p[c] & 0xF8) + 4);
      });
      if (seq.detections) {
        for (const Detection& d : seq.detections->find(fr.key)) {
          const SemanticClass* c = seq.detections->classes.findById(d.class_id);
          const cv::Scalar col =
              c && c->is_static ? cv::Scalar(80, 220, 80) : cv::Scalar(40, 80, 255);
          const cv::Rect r(cv::Point(static_cast<int>(d.box.x * s), static_cast<int>(d.box.y * s)),
                           cv::Point(static_cast<int>((d.box.x + d.box.width) * s),
                                     static_cast<int>((d.box.y + d.box.height) * s)));
          cv::rectangle(bgr, r, col, 1, cv::LINE_AA);
          cv::putText(bgr, c ? c->name : "?", r.tl() + cv::Point(2, 10), cv::FONT_HERSHEY_PLAIN,
                      0.75, col, 1, cv::LINE_AA);
        }
      }
      cv::rectangle(bgr, cv::Rect(0, 0, bgr.cols, 16), cv::Scalar(0, 0, 0), cv::FILLED);
      cv::putText(bgr, seq.name, cv::Point(4, 12), cv::FONT_HERSHEY_PLAIN, 0.9,
                  cv::Scalar(255, 255, 255), 1, cv::LINE_AA);
      tiles.push_back(bgr);
    }
  }
  if (tiles.empty()) throw InputError(dataset_dir.string() + ": no frames for a contact sheet");
  const int th = tiles[0].rows, tw = tiles[0].cols;
  const int cols = std::min(opt.columns, static_cast<int>(tiles.size()));
  const int rows = (static_cast<int>(tiles.size()) + cols - 1) / cols;
  cv::Mat sheet(rows * (th + 2), cols * (tw + 2), CV_8UC3, cv::Scalar(30, 30, 30));
  for (size_t i = 0; i < tiles.size(); ++i) {
    const int r = static_cast<int>(i) / cols, c = static_cast<int>(i) % cols;
    cv::Mat t = tiles[i];
    if (t.rows != th || t.cols != tw) cv::resize(t, t, cv::Size(tw, th));
    t.copyTo(sheet(cv::Rect(c * (tw + 2) + 1, r * (th + 2) + 1, tw, th)));
  }
  return sheet;
}

}  // namespace semloc
