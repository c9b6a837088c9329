// semloc features: detect and describe the features of one image, time it, write them as CSV.
#include <algorithm>
#include <iostream>
#include <memory>

#include "commands.h"
#include "semloc/features/extractor.h"
#include "semloc/features/surf/surf_extractor.h"
#include "semloc/features/xfeat/xfeat_extractor.h"
#include "semloc/io/features_csv.h"
#include "semloc/io/image.h"
#include "semloc/util/atomic_file.h"
#include "semloc/util/error.h"
#include "semloc/util/statistics.h"
#include "semloc/util/stopwatch.h"

namespace semloc::cli {

namespace {

// The command's inputs and outputs; the extractor's settings are ExtractorOptions' own fields,
// with surf (the paper's detector) instead of the struct's sift, at its fixed threshold unless
// --dynamic is given.
struct FeaturesArgs {
  std::string image, dynamic_method = "onepass", mask, out;
  int repeat = 1;
  int threads = 1;  // surf::SurfOptions::threads, xfeat::XFeatOptions::threads
  ExtractorOptions o{.name = "surf"};
  std::function<void()> finish_extractor, finish_model;
};

void runFeatures(const FeaturesArgs& a) {
  require(a.repeat >= 1, "--repeat must be >= 1");
  require(a.threads == 1 || a.o.name == "surf" || a.o.name == "xfeat",
          "--threads needs --features surf or xfeat");
  const ExtractorOptions& o = a.o;
  const bool sequential = a.dynamic_method == "sequential";
  require(!sequential || o.dynamic(),
          "--dynamic-method sequential needs --features surf and --dynamic MIN:MAX");
  const cv::Mat gray = loadGray(a.image);
  cv::Mat mask;
  if (!a.mask.empty()) {
    mask = loadGray(a.mask);
    if (mask.size() != gray.size())
      throw InputError(a.mask + ": mask size differs from the image's");
  }
  std::vector<double> ms;
  Features f;
  for (int r = 0; r < a.repeat; ++r) {
    // A fresh extractor per run: the sequential method would otherwise carry its threshold.
    std::unique_ptr<FeatureExtractor> ex;
    if (o.name == "surf") {
      auto so = SurfExtractor::surfOptions(o);
      if (sequential) so.mode = surf::ThresholdMode::kSequential;
      so.threads = a.threads;
      ex = std::make_unique<SurfExtractor>(o, so);
    } else if (o.name == "xfeat") {
      ex = std::make_unique<XFeatExtractor>(o, a.threads);
    } else {
      ex = createExtractor(o);
    }
    const Stopwatch timer;
    f = ex->extract(gray, mask);
    ms.push_back(timer.ms());
  }
  std::cout << "keypoints " << f.size() << "\n";
  std::cout << "time_ms " << median(ms) << " (median of " << a.repeat << ")\n";
  if (!a.out.empty()) {
    writeFileAtomic(a.out, featuresToCsv(f));
    std::cout << "wrote " << a.out << "\n";
  }
}

}  // namespace

void registerFeatures(CLI::App& app) {
  auto args = std::make_shared<FeaturesArgs>();
  auto* cmd = app.add_subcommand(
      "features", "Detect and describe the features of one image; print count and time");
  cmd->add_option("IMAGE", args->image, "Image (read as 8-bit grayscale)")->required();
  ExtractorOptions& o = args->o;
  args->finish_extractor = addExtractorOptions(cmd, o.name, o.dynamic_min, o.dynamic_max);
  cmd->add_option("--threshold", o.threshold,
                  "Detector threshold (surf: Hessian, default 400); < 0 = the default")
      ->capture_default_str();
  cmd->add_option("--dynamic-method", args->dynamic_method,
                  "surf dynamic threshold: onepass (stateless) | sequential (Astrobee's)")
      ->check(CLI::IsMember({"onepass", "sequential"}))
      ->capture_default_str();
  cmd->add_option("--mask", args->mask, "Mask image (non-zero = detect there)");
  cmd->add_option("--max-features", o.max_features,
                  "Keep the N best keypoints (0 = extractor default; xfeat: 4096)")
      ->capture_default_str();
  cmd->add_flag("--masked-input", o.masked_input,
                "xfeat: run the network on the masked image (default: the mask selects keypoints "
                "after the network)");
  args->finish_model = addModelOption(cmd, o.model, o.name, nullptr);
  cmd->add_flag("--upright", o.upright, "No orientation");
  cmd->add_flag("--extended", o.extended, "128-D descriptors (surf)");
  cmd->add_option("--threads", args->threads,
                  "surf, xfeat: worker threads (the same features for any count)")
      ->capture_default_str();
  cmd->add_option("--repeat", args->repeat, "Runs to time (the median is printed)")
      ->capture_default_str();
  cmd->add_option(
      "--out", args->out,
      "CSV of keypoints and descriptors (x,y,size,angle,response,octave,laplacian,d..)");
  cmd->callback([args] {
    args->finish_extractor();
    args->finish_model();
    runFeatures(*args);
  });
}

}  // namespace semloc::cli
