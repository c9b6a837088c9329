// The ISS detector semloc ships (models/iss_detector_416x288.onnx, trained by
// training/iss_detector): it loads with its card, through the generic single-stage-rows decoder,
// and finds correct boxes on frames of a synthetic seed it was not trained on.
#include <gtest/gtest.h>

#include <filesystem>

#include "semloc/detection/detect_images.h"
#include "semloc/detection/detector.h"
#include "semloc/io/dataset.h"
#include "semloc/semantic/box_iou.h"
#include "semloc/semantic/detections.h"
#include "semloc/synth/generator.h"
#include "support/cli.h"
#include "support/test_paths.h"
#include "synth/synth_test_util.h"

namespace semloc {
namespace {

namespace fs = std::filesystem;

fs::path issModel() { return test::sourceRoot() / "models" / "iss_detector_416x288.onnx"; }

// Boxes of `est` that match an unmatched ground-truth box of the same class at IoU >= 0.5.
int correctBoxes(const std::vector<Detection>& est, const std::vector<Detection>& gt) {
  std::vector<bool> used(gt.size(), false);
  int n = 0;
  for (const Detection& d : est)
    for (size_t g = 0; g < gt.size(); ++g)
      if (!used[g] && gt[g].class_id == d.class_id && boxIou(gt[g].box, d.box) >= 0.5) {
        used[g] = true;
        ++n;
        break;
      }
  return n;
}

TEST(IssDetectorModel, LoadsAndFindsBoxesOnAnUnseenSyntheticSeed) {
  if (!fs::exists(issModel())) GTEST_SKIP() << "ISS model not found at " << issModel();
  DetectorOptions o;
  o.model = issModel();
  Detector det(o);
  EXPECT_EQ(det.card().decoder, DecoderFamily::kSingleStageRows);
  EXPECT_EQ(det.card().classes.size(), ClassSet::defaultIss().size());

  test::TempDir tmp;
  SynthOptions so = test::smallSynthOptions({"td_yaw"}, 3, 4);
  so.seed = 901;  // neither a training seed (1000+) nor the held-out measurement seed (900)
  generateSynthDataset(so, tmp.path());
  const SequenceData seq = readSequence(tmp / "td_yaw", {.detections_file = "detections_gt.json"});
  ASSERT_TRUE(seq.detections);
  int correct = 0, truth = 0;
  for (const SequenceFrame& f : seq.frames) {
    const std::vector<Detection> boxes = det.detect(readDetectImage(f.image));
    const std::vector<Detection>& gt = seq.detections->find(f.key);
    correct += correctBoxes(boxes, gt);
    truth += static_cast<int>(gt.size());
  }
  // Recorded with the shipped model: 21 of the 37 ground-truth boxes of the three gray/ frames
  // found at the card's score (0.3); the bound leaves room for other CPUs' arithmetic.
  EXPECT_GE(correct, 15) << correct << " of " << truth;
}

}  // namespace
}  // namespace semloc
