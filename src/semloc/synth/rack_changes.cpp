#include "semloc/synth/rack_changes.h"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>

#include "semloc/util/error.h"

namespace semloc {

RackChangeOptions RackChangeOptions::forLevel(ChangeLevel level) {
  RackChangeOptions o;
  if (level == ChangeLevel::kHeavy) {
    o.cell = 0.8;
    o.label_removed = 0.35;
    o.cable = 0.6;
    o.label_added = 0.45;
    o.tape_added = 0.4;
    o.paper_added = 0.3;
    o.strapped = 0.12;
  } else if (level == ChangeLevel::kLight) {
    o.cell = 0.3;
    o.label_removed = 0.12;
    o.cable = 0.15;
    o.label_added = 0.2;
    o.tape_added = 0.15;
    o.paper_added = 0.1;
    o.strapped = 0.03;
  }
  return o;
}

void RackChangeOptions::Check() const {
  for (double p :
       {cell, swap_share, label_removed, cable, label_added, tape_added, paper_added, strapped})
    require(p >= 0 && p <= 1, "rack changes: probabilities must be in [0, 1]");
  require(radius_m > 0, "rack changes: radius must be positive");
}

nlohmann::json RackChangeOptions::toJson() const {
  return {{"cell", cell},
          {"swap_share", swap_share},
          {"label_removed", label_removed},
          {"cable", cable},
          {"label_added", label_added},
          {"tape_added", tape_added},
          {"paper_added", paper_added},
          {"strapped", strapped},
          {"radius_m", radius_m}};
}

nlohmann::json RegionChange::toJson() const {
  return {{"id", id},
          {"wall", wall_name},
          {"panel", panel},
          {"region", region},
          {"region_kind", region_kind},
          {"change", change},
          {"rect_m", {rect_m[0], rect_m[1], rect_m[2], rect_m[3]}}};
}

namespace {

// The state of one panel while its changes are drawn.
struct PanelWork {
  int wall = 0, panel = 0;
  cv::Mat tex;                  // year-0 texels (a shared header: textures may be added meanwhile)
  std::vector<cv::Rect> taken;  // overlays so far (they must not overlap)

  bool free(const cv::Rect& r) const {
    for (const cv::Rect& t : taken)
      if ((t & r).area() > 0) return false;
    return true;
  }
};

class RackChanger {
 public:
  RackChanger(SynthWorld& w, const TextureFactory& t, SceneState& s, SynthRng& rng)
      : w_(w), t_(t), s_(s), rng_(rng) {}

  void panel(const RackChangeOptions& opt, int wall, int panel) {
    const WallFace& f = w_.walls[wall];
    PanelWork p{wall, panel, w_.textures[f.panel_textures[panel]].level(0), {}};
    const std::vector<PanelRegion>& regs = f.panel_regions[panel];
    for (size_t i = 0; i < regs.size(); ++i) {
      const PanelRegion& r = regs[i];
      if ((r.kind == "sub_panel" || r.kind == "drawer") && chance(rng_, opt.cell))
        changeCell(p, static_cast<int>(i), r, chance(rng_, opt.swap_share));
    }
    for (size_t i = 0; i < regs.size(); ++i) {
      const PanelRegion& r = regs[i];
      if (r.kind == "label" && chance(rng_, opt.label_removed) && p.free(r.rect))
        overlay(p, static_cast<int>(i), r.kind, "label_removed", r.rect, r.under.clone());
      if (r.kind == "cable_run" && chance(rng_, opt.cable) && p.free(r.rect)) {
        cv::Mat img = r.under.clone();
        t_.drawCable(rng_, img);
        overlay(p, static_cast<int>(i), r.kind, "cable_rerouted", r.rect, img);
      }
    }
    for (int k = 0; k < 3; ++k)
      if (chance(rng_, opt.label_added)) addLabel(p);
    if (chance(rng_, opt.tape_added)) addTape(p);
    if (chance(rng_, opt.paper_added)) addPaper(p);
    if (chance(rng_, opt.strapped)) strap(p);
  }

  std::vector<RegionChange> changes;

 private:
  cv::Mat crop(const PanelWork& p, const cv::Rect& r) const { return p.tex(r).clone(); }

  void changeCell(PanelWork& p, int index, const PanelRegion& r, bool swap) {
    if (!p.free(r.rect)) return;
    cv::Mat img = crop(p, r.rect);
    const cv::Rect inner(3, 3, img.cols - 6, img.rows - 6);
    if (inner.width < 8 || inner.height < 8) return;
    if (swap) {  // a drawer of another rack, fitted into this cell
      const WallFace& of = w_.walls[uniformInt(rng_, 0, 3)];
      const int op = uniformInt(rng_, 0, static_cast<int>(of.panel_textures.size()) - 1);
      std::vector<cv::Rect> cells;
      for (const PanelRegion& q : of.panel_regions[op])
        if (q.kind == "sub_panel" || q.kind == "drawer") cells.push_back(q.rect);
      if (cells.empty()) return;
      const cv::Rect src = cells[uniformInt(rng_, 0, static_cast<int>(cells.size()) - 1)];
      cv::Mat other;
      const cv::Mat other_tex = w_.textures[of.panel_textures[op]].level(0);
      cv::resize(other_tex(src), other, inner.size(), 0, 0, cv::INTER_AREA);
      other.copyTo(img(inner));
    } else {  // new content: other crops of the real images, new labels
      t_.realPatch(rng_, inner.width, inner.height).copyTo(img(inner));
      const int labels = uniformInt(rng_, 0, 2);
      for (int l = 0; l < labels; ++l) {
        const int text = uniformInt(rng_, 9, 16);  // last argument first
        const int y = uniformInt(rng_, 8, std::max(9, img.rows - 40));
        const int x = uniformInt(rng_, 8, std::max(9, img.cols - 140));
        t_.drawLabel(rng_, img, cv::Point(x, y), text);
      }
    }
    cv::rectangle(img, cv::Rect(0, 0, img.cols, img.rows), cv::Scalar(35), 3, cv::LINE_AA);
    overlay(p, index, r.kind, swap ? "drawer_swapped" : "redrawn", r.rect, img);
  }

  // A random free spot of size `sz` on the panel (inside its frame), or an empty rect.
  cv::Rect spot(const PanelWork& p, cv::Size sz) {
    const int w = p.tex.cols, h = p.tex.rows;
    if (sz.width >= w - 40 || sz.height >= h - 40) return {};
    for (int attempt = 0; attempt < 12; ++attempt) {
      const int y = uniformInt(rng_, 20, h - 20 - sz.height);  // last argument first
      const int x = uniformInt(rng_, 20, w - 20 - sz.width);
      const cv::Rect r(x, y, sz.width, sz.height);
      if (p.free(r)) return r;
    }
    return {};
  }

  void addLabel(PanelWork& p) {
    cv::Mat scratch(80, 320, CV_8U, cv::Scalar(0));
    const cv::Rect card = t_.drawLabel(rng_, scratch, cv::Point(1, 1), uniformInt(rng_, 10, 18));
    const cv::Rect r = spot(p, card.size());
    if (r.empty()) return;
    cv::Mat img = crop(p, r);
    cv::Mat mask = scratch(card) > 0;
    scratch(card).copyTo(img, mask);
    overlay(p, -1, "new", "label_added", r, img);
  }

  void addTape(PanelWork& p) {
    const bool across = chance(rng_, 0.6);
    const int len = uniformInt(rng_, 80, 260), wid = uniformInt(rng_, 12, 24);
    const cv::Rect r = spot(p, across ? cv::Size(len, wid) : cv::Size(wid, len));
    if (r.empty()) return;
    cv::Mat img = crop(p, r);
    const int c = chance(rng_, 0.5) ? uniformInt(rng_, 200, 240) : uniformInt(rng_, 30, 70);
    img.setTo(cv::Scalar(c));
    for (int k = 0; k < 3; ++k) {                        // marker writing on the tape
      const int ay = uniformInt(rng_, 2, img.rows - 3);  // last argument first
      const cv::Point a(uniformInt(rng_, 2, img.cols - 3), ay);
      const int dy = uniformInt(rng_, -6, 6);
      const cv::Point d(uniformInt(rng_, -10, 10), dy);
      cv::line(img, a, a + d, cv::Scalar(c > 128 ? 30 : 220), 1, cv::LINE_AA);
    }
    overlay(p, -1, "new", "tape_added", r, img);
  }

  void addPaper(PanelWork& p) {
    const int height = uniformInt(rng_, 120, 150);  // last argument first
    const cv::Rect r = spot(p, cv::Size(uniformInt(rng_, 90, 110), height));
    if (r.empty()) return;
    cv::Mat img(r.size(), CV_8U, cv::Scalar(uniformInt(rng_, 215, 245)));
    for (int y = 10; y < img.rows - 8; y += uniformInt(rng_, 7, 11)) {  // lines of text
      int x = 6;
      while (x < img.cols - 12) {
        const int wl = uniformInt(rng_, 4, 22);
        cv::line(img, cv::Point(x, y), cv::Point(std::min(img.cols - 6, x + wl), y),
                 cv::Scalar(uniformInt(rng_, 20, 70)), 1, cv::LINE_AA);
        x += wl + uniformInt(rng_, 3, 6);
      }
    }
    cv::rectangle(img, cv::Rect(0, 0, img.cols, img.rows), cv::Scalar(150), 1);
    cv::rectangle(img, cv::Rect(img.cols / 2 - 12, 0, 24, 6), cv::Scalar(200), cv::FILLED);  // tape
    overlay(p, -1, "new", "paper_added", r, img);
  }

  void strap(const PanelWork& p) {
    ObjectFactory factory(w_, t_);
    SceneObject o = factory.make(rng_, "stowage");
    const WallFace& f = w_.walls[p.wall];
    const double u = (p.panel + 0.5) * f.panel_width;
    if (!factory.placeNear(rng_, o, s_, p.wall, u, uniform(rng_, 0.5, f.height - 0.5), 0.3)) return;
    RegionChange c;
    c.id = o.id;
    c.wall = p.wall;
    c.wall_name = f.name;
    c.panel = p.panel;
    c.region_kind = "new";
    c.change = "strapped";
    c.rect_m = {o.footprint_center.x() - o.footprint_half.x(),
                o.footprint_center.y() - o.footprint_half.y(),
                o.footprint_center.x() + o.footprint_half.x(),
                o.footprint_center.y() + o.footprint_half.y()};
    changes.push_back(c);
    s_.objects.push_back(std::move(o));
  }

  // A flush object showing `img` over `r` (texels of the panel).
  void overlay(PanelWork& p, int index, const std::string& region_kind, const std::string& change,
               const cv::Rect& r, const cv::Mat& img) {
    const WallFace& f = w_.walls[p.wall];
    const double sx = f.panel_width / p.tex.cols, sy = f.height / p.tex.rows;
    SceneObject o;
    o.id = w_.next_object_id++;
    o.kind = "rack_change";
    o.name = "rack_change_" + std::to_string(o.id);
    BoxPart part;
    part.half = {r.width * sx / 2, r.height * sy / 2, 0.0003};
    part.center = {0, 0, -0.0004};
    part.tex_front = w_.addTexture(img);
    part.tex_side = part.tex_front;
    o.parts.push_back(part);
    o.footprint_half = part.half.head<2>();
    const double u = p.panel * f.panel_width + (r.x + r.width / 2.0) * sx;
    const double v = (r.y + r.height / 2.0) * sy;
    o.wall = p.wall;
    o.footprint_center = {u, v};
    o.pose = w_.wallFrame(p.wall, u, v);
    RegionChange c;
    c.id = o.id;
    c.wall = p.wall;
    c.wall_name = f.name;
    c.panel = p.panel;
    c.region = index;
    c.region_kind = region_kind;
    c.change = change;
    c.rect_m = {p.panel * f.panel_width + r.x * sx, r.y * sy,
                p.panel * f.panel_width + r.br().x * sx, r.br().y * sy};
    changes.push_back(c);
    p.taken.push_back(r);
    s_.objects.push_back(std::move(o));
  }

  SynthWorld& w_;
  const TextureFactory& t_;
  SceneState& s_;
  SynthRng& rng_;
};

}  // namespace

std::vector<RegionChange> applyRackChanges(SynthWorld& world, const TextureFactory& textures,
                                           const SequencePath& path, const RackChangeOptions& opt,
                                           SceneState& state, SynthRng& rng) {
  opt.Check();
  std::vector<Eigen::Vector3d> eyes;
  for (int k = 0; k < 5; ++k) eyes.push_back(path.pose((path.frames - 1) * k / 4.0).translation());
  RackChanger changer(world, textures, state, rng);
  for (int wall = 0; wall < 4; ++wall) {
    const WallFace& f = world.walls[wall];
    for (int p = 0; p < static_cast<int>(f.panel_textures.size()); ++p) {
      const Eigen::Vector3d c = world.wallPoint(wall, (p + 0.5) * f.panel_width, f.height / 2);
      double d = 1e9;
      for (const auto& e : eyes) d = std::min(d, (e - c).norm());
      if (d <= opt.radius_m) changer.panel(opt, wall, p);
    }
  }
  return std::move(changer.changes);
}

}  // namespace semloc
