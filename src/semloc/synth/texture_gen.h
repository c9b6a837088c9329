#pragma once

#include <filesystem>
#include <opencv2/core.hpp>
#include <random>
#include <string>
#include <vector>

namespace semloc {

// A region of a rack panel texture (texel rectangle) that a later session may change: a drawer or
// sub-panel cell, a label card, a hazard stripe strip or the panel's cable run.
struct PanelRegion {
  std::string kind;  // drawer (plain, latches) | sub_panel (real-image content) | label | stripe
                     // | cable_run
  cv::Rect rect;     // texels of the panel texture
  cv::Mat under;     // labels and cable runs: the texels under them before they were drawn
};

// Small helpers on a seeded generator (every random choice of the generator goes through one).
// At most one draw per call's arguments: C++ leaves the order in which a call's arguments are
// evaluated unspecified, so two draws in one call made g++ and clang render different scenes.
// Where a call once held several draws they are made before it, last argument first (the order
// g++ used), which keeps every dataset made before byte-identical; "last argument first" marks
// those places.
using SynthRng = std::mt19937_64;
double uniform(SynthRng& rng, double a, double b);
int uniformInt(SynthRng& rng, int a, int b);  // inclusive
bool chance(SynthRng& rng, double p);
double gaussian(SynthRng& rng, double sigma);

// Makes the 8-bit texture images of the synthetic ISS module: rack panels built from crops of the
// real ISS images (flips, scale, contrast) plus procedural detail (labels with random text,
// rivets, stripes, cable runs), and the faces of the objects. With an empty folder path the
// panels are procedural; a folder without a usable image is an InputError. Texel size: kTexelM
// metres.
class TextureFactory {
 public:
  static constexpr double kTexelM = 0.002;

  explicit TextureFactory(const std::filesystem::path& real_image_dir);
  bool usesRealImages() const { return !real_.empty(); }
  const std::vector<std::string>& realImageNames() const { return real_names_; }
  const std::vector<cv::Mat>& realImages() const { return real_; }

  // A rack front; `regions` (optional) receives its changeable regions.
  cv::Mat rackPanel(SynthRng& rng, int w, int h, std::vector<PanelRegion>* regions = nullptr) const;
  cv::Mat endWall(SynthRng& rng, int w, int h) const;
  cv::Mat handrail(SynthRng& rng) const;  // 256 x 16: tape, colour bands, markings
  cv::Mat plain(SynthRng& rng, int w, int h, int base, double noise) const;
  // Per-instance appearance: w x h texels (louvre pitch, grille or louvres, screws, label, grime).
  cv::Mat vent(SynthRng& rng, int w, int h) const;
  // Light panel: frame, diffuser pattern, label, per-instance brightness (often saturated).
  cv::Mat lightPanel(SynthRng& rng) const;
  cv::Mat hatch(SynthRng& rng) const;
  cv::Mat dock(SynthRng& rng) const;
  cv::Mat sign(SynthRng& rng) const;
  cv::Mat cargoBag(SynthRng& rng, int w, int h) const;  // richly textured front
  cv::Mat fabric(SynthRng& rng, int w, int h, int base) const;
  cv::Mat stowage(SynthRng& rng, int w, int h) const;  // unlabelled bag: moderate texture
  cv::Mat laptopScreen(SynthRng& rng) const;
  cv::Mat laptopBase(SynthRng& rng) const;
  cv::Mat flag() const;

  // A crop of a real image (or a procedural patch), flipped/scaled/contrast-jittered, w x h.
  cv::Mat realPatch(SynthRng& rng, int w, int h) const;
  // Draws a label (light card, random text) with its top-left at `at`, text height ~`px`.
  // Returns the card's rectangle.
  cv::Rect drawLabel(SynthRng& rng, cv::Mat& img, cv::Point at, int px) const;
  // A re-routed cable across `img` (clamps included); returns its bounding rectangle.
  cv::Rect drawCable(SynthRng& rng, cv::Mat& img) const;
  // Grime: faint low-frequency blotches, in place.
  void addGrime(SynthRng& rng, cv::Mat& img, double strength) const;

 private:
  cv::Mat proceduralPatch(SynthRng& rng, int w, int h) const;
  void drawRivets(SynthRng& rng, cv::Mat& img, const cv::Rect& r) const;
  void drawScrews(SynthRng& rng, cv::Mat& img, int inset, int radius) const;
  void drawStripes(SynthRng& rng, cv::Mat& img, const cv::Rect& r) const;

  std::vector<cv::Mat> real_;
  std::vector<std::string> real_names_;
};

std::string randomLabelText(SynthRng& rng);

}  // namespace semloc
