#pragma once

#include <filesystem>
#include <memory>
#include <opencv2/core.hpp>
#include <string>

#include "semloc/io/hloc_h5.h"
#include "semloc/pipeline/two_view.h"

namespace semloc {

// hloc's features.h5 and matches.h5 as the matches of semloc's two-view pairs (runTwoViewExternal):
// the way SuperPoint+SuperGlue (or any hloc extractor and matcher) matches come to semloc's
// semantic filter. Image names are hloc's: relative to the folder hloc read the images from.
struct HlocMatchFiles {
  std::filesystem::path features;  // features.h5
  std::filesystem::path matches;   // matches.h5
};

class HlocPairSource {
 public:
  // Opens both files; throws InputError naming the file (missing, not HDF5, corrupt).
  explicit HlocPairSource(const HlocMatchFiles& files);

  // The keypoints of both images and their matches. `size0`/`size1`: the images' sizes, which
  // the files' image_size (when stored) must equal and the keypoints must lie in (half a pixel
  // of slack). Throws InputError naming the file, the image or the pair. Thread-safe.
  ExternalMatches pair(const std::string& name0, const std::string& name1, cv::Size size0,
                       cv::Size size1) const;

  const HlocMatchFiles& files() const { return files_; }

 private:
  std::vector<cv::KeyPoint> keypoints(const std::string& name, cv::Size size) const;

  HlocMatchFiles files_;
  HlocFeaturesFile features_;
  HlocMatchesFile matches_;
};

}  // namespace semloc
