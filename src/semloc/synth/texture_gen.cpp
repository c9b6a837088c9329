#include "semloc/synth/texture_gen.h"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>

#include "semloc/util/atomic_file.h"
#include "semloc/util/error.h"
#include "semloc/util/image_codec.h"

namespace semloc {

namespace fs = std::filesystem;

double uniform(SynthRng& rng, double a, double b) {
  // Own mapping (not std::uniform_real_distribution) so that files are identical across
  // standard libraries.
  const double u = static_cast<double>(rng() >> 11) * (1.0 / 9007199254740992.0);
  return a + (b - a) * u;
}
int uniformInt(SynthRng& rng, int a, int b) {
  if (b <= a) return a;
  return a + static_cast<int>(rng() % static_cast<uint64_t>(b - a + 1));
}
bool chance(SynthRng& rng, double p) { return uniform(rng, 0, 1) < p; }
double gaussian(SynthRng& rng, double sigma) {
  const double u1 = std::max(uniform(rng, 0, 1), 1e-300);
  const double u2 = uniform(rng, 0, 1);
  return sigma * std::sqrt(-2 * std::log(u1)) * std::cos(2 * M_PI * u2);
}

std::string randomLabelText(SynthRng& rng) {
  static const char* words[] = {
      "JEM",  "PWR",  "DATA",  "CAUTION", "RACK", "ELM",    "ISPR",    "120V",    "VENT",
      "AIR",  "CO2",  "WATER", "FAN",     "PUMP", "SAMPLE", "PAYLOAD", "NO STEP", "HOT",
      "PULL", "PUSH", "OPEN",  "CLOSE",   "KEEP", "CLEAR",  "MSS",     "EXPRESS", "CTB",
      "LAB",  "FIRE", "PORT",  "J1",      "A3",   "F5",     "D2",      "RSR"};
  const int n = uniformInt(rng, 1, 3);
  std::string s;
  for (int i = 0; i < n; ++i) {
    if (i) s += ' ';
    if (chance(rng, 0.3)) {
      s += static_cast<char>('A' + uniformInt(rng, 0, 25));
      s += std::to_string(uniformInt(rng, 1, 999));
    } else {
      s += words[uniformInt(rng, 0, static_cast<int>(std::size(words)) - 1)];
    }
  }
  return s;
}

TextureFactory::TextureFactory(const fs::path& dir) {
  std::error_code ec;
  if (dir.empty()) return;
  if (!fs::is_directory(dir, ec)) throw InputError(dir.string() + ": texture folder not found");
  std::vector<fs::path> files;
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    const auto ext = e.path().extension().string();
    if (ext == ".jpg" || ext == ".png" || ext == ".jpeg") files.push_back(e.path());
  }
  std::sort(files.begin(), files.end());
  for (const auto& f : files) {
    cv::Mat m = decodeImage(readFile(f), DecodeColor::kGray);
    if (m.empty() || m.cols < 200 || m.rows < 200) continue;
    real_.push_back(m);
    real_names_.push_back(f.filename().string());
  }
  if (real_.empty())
    throw InputError(dir.string() +
                     ": no texture image (.jpg/.jpeg/.png, at least 200x200) in this folder");
}

cv::Mat TextureFactory::proceduralPatch(SynthRng& rng, int w, int h) const {
  // Multi-scale noise plus boxes, knobs, lines and text: dense corner-like structure.
  cv::Mat img(h, w, CV_32F);
  img.setTo(uniform(rng, 110, 170));
  for (int scale : {64, 16, 4}) {
    cv::Mat small(std::max(2, h / scale), std::max(2, w / scale), CV_32F);
    for (int y = 0; y < small.rows; ++y)
      for (int x = 0; x < small.cols; ++x) small.at<float>(y, x) = gaussian(rng, 12.0);
    cv::Mat up;
    cv::resize(small, up, img.size(), 0, 0, cv::INTER_CUBIC);
    img += up;
  }
  cv::Mat out;
  img.convertTo(out, CV_8U);
  const int n = std::max(4, w * h / 4000);
  for (int i = 0; i < n; ++i) {
    const int kind = uniformInt(rng, 0, 3);
    const int py = uniformInt(rng, 0, h - 1);  // last argument first, here and below
    const cv::Point p(uniformInt(rng, 0, w - 1), py);
    const int c = uniformInt(rng, 20, 235);
    if (kind == 0) {
      const int thickness = chance(rng, 0.5) ? cv::FILLED : 2;
      const int dy = uniformInt(rng, 6, 40);
      const cv::Point d(uniformInt(rng, 6, 60), dy);
      cv::rectangle(out, p, p + d, cv::Scalar(c), thickness, cv::LINE_AA);
    } else if (kind == 1) {
      cv::circle(out, p, uniformInt(rng, 3, 14), cv::Scalar(c), cv::FILLED, cv::LINE_AA);
    } else if (kind == 2) {
      const int thickness = uniformInt(rng, 1, 4);
      const int dy = uniformInt(rng, -80, 80);
      const cv::Point d(uniformInt(rng, -80, 80), dy);
      cv::line(out, p, p + d, cv::Scalar(c), thickness, cv::LINE_AA);
    } else {
      const double scale = uniform(rng, 0.3, 0.7);
      cv::putText(out, randomLabelText(rng), p, cv::FONT_HERSHEY_SIMPLEX, scale, cv::Scalar(c), 1,
                  cv::LINE_AA);
    }
  }
  return out;
}

cv::Mat TextureFactory::realPatch(SynthRng& rng, int w, int h) const {
  if (real_.empty()) return proceduralPatch(rng, w, h);
  const cv::Mat& src = real_[uniformInt(rng, 0, static_cast<int>(real_.size()) - 1)];
  // Source pixels per texel: the real nav_cam images show the racks at about 3 mm per pixel, so
  // 0.5-0.95 source pixels per 2 mm texel keeps their scale (and their feature density).
  double s = uniform(rng, 0.5, 0.95);
  int cw = static_cast<int>(w * s), ch = static_cast<int>(h * s);
  const double fit = std::min({1.0, (src.cols - 2.0) / cw, (src.rows - 2.0) / ch});
  cw = std::max(8, static_cast<int>(cw * fit));
  ch = std::max(8, static_cast<int>(ch * fit));
  const int x = uniformInt(rng, 0, src.cols - cw), y = uniformInt(rng, 0, src.rows - ch);
  cv::Mat crop;
  cv::resize(src(cv::Rect(x, y, cw, ch)), crop, cv::Size(w, h), 0, 0,
             cw > w ? cv::INTER_AREA : cv::INTER_LINEAR);
  const int flip = uniformInt(rng, 0, 3);  // none, vertical, horizontal, both
  if (flip == 1) cv::flip(crop, crop, 0);
  if (flip == 2) cv::flip(crop, crop, 1);
  if (flip == 3) cv::flip(crop, crop, -1);
  // Contrast/brightness jitter around the mean; keeps the panels distinct.
  const double mean = cv::mean(crop)[0];
  const double contrast = uniform(rng, 0.8, 1.35);
  const double target = uniform(rng, 100, 165);
  crop.convertTo(crop, CV_8U, contrast, target - contrast * mean);
  return crop;
}

cv::Rect TextureFactory::drawLabel(SynthRng& rng, cv::Mat& img, cv::Point at, int px) const {
  const std::string text = randomLabelText(rng);
  const double scale = px / 22.0;
  int base = 0;
  const int thick = std::max(1, px / 9);
  const cv::Size ts = cv::getTextSize(text, cv::FONT_HERSHEY_SIMPLEX, scale, thick, &base);
  const int pad = std::max(3, px / 3);
  const cv::Rect card(at.x, at.y, ts.width + 2 * pad, ts.height + 2 * pad + base);
  const bool dark = chance(rng, 0.2);
  const int bg = dark ? uniformInt(rng, 30, 60) : uniformInt(rng, 205, 245);
  cv::rectangle(img, card, cv::Scalar(bg), cv::FILLED, cv::LINE_AA);
  cv::rectangle(img, card, cv::Scalar(dark ? 200 : 60), 1, cv::LINE_AA);
  cv::putText(img, text, cv::Point(at.x + pad, at.y + pad + ts.height), cv::FONT_HERSHEY_SIMPLEX,
              scale, cv::Scalar(dark ? 230 : uniformInt(rng, 10, 50)), thick, cv::LINE_AA);
  // Anti-aliased edges reach one texel beyond the card.
  return (card + cv::Size(2, 2) - cv::Point(1, 1)) & cv::Rect(0, 0, img.cols, img.rows);
}

void TextureFactory::addGrime(SynthRng& rng, cv::Mat& img, double strength) const {
  cv::Mat small(std::max(2, img.rows / 24), std::max(2, img.cols / 24), CV_32F);
  for (int y = 0; y < small.rows; ++y)
    for (int x = 0; x < small.cols; ++x)
      small.at<float>(y, x) = static_cast<float>(std::max(0.0, gaussian(rng, 1.0)) * strength);
  cv::Mat up, f;
  cv::resize(small, up, img.size(), 0, 0, cv::INTER_CUBIC);
  img.convertTo(f, CV_32F);
  f -= up;
  f.convertTo(img, CV_8U);
}

void TextureFactory::drawScrews(SynthRng& rng, cv::Mat& img, int inset, int radius) const {
  const int c = uniformInt(rng, 50, 110);
  const cv::Point pts[] = {{inset, inset},
                           {img.cols - 1 - inset, inset},
                           {inset, img.rows - 1 - inset},
                           {img.cols - 1 - inset, img.rows - 1 - inset}};
  for (const cv::Point& p : pts) {
    if (chance(rng, 0.1)) continue;  // a missing screw
    cv::circle(img, p, radius, cv::Scalar(c), cv::FILLED, cv::LINE_AA);
    const double a = uniform(rng, 0, M_PI);
    const cv::Point d(static_cast<int>(radius * std::cos(a)),
                      static_cast<int>(radius * std::sin(a)));
    cv::line(img, p - d, p + d, cv::Scalar(std::min(255, c + 90)), 1, cv::LINE_AA);
  }
}

void TextureFactory::drawRivets(SynthRng& rng, cv::Mat& img, const cv::Rect& r) const {
  const int c = uniformInt(rng, 60, 100);
  for (const cv::Point& p : {r.tl() + cv::Point(8, 8), cv::Point(r.br().x - 9, r.y + 8),
                             cv::Point(r.x + 8, r.br().y - 9), r.br() - cv::Point(9, 9)}) {
    cv::circle(img, p, 4, cv::Scalar(c), cv::FILLED, cv::LINE_AA);
    cv::circle(img, p + cv::Point(-1, -1), 1, cv::Scalar(220), cv::FILLED, cv::LINE_AA);
  }
}

void TextureFactory::drawStripes(SynthRng& rng, cv::Mat& img, const cv::Rect& r) const {
  cv::Mat roi = img(r & cv::Rect(0, 0, img.cols, img.rows));
  const int period = uniformInt(rng, 14, 26);
  const int a = uniformInt(rng, 20, 60), b = uniformInt(rng, 180, 230);
  for (int y = 0; y < roi.rows; ++y)
    for (int x = 0; x < roi.cols; ++x)
      roi.at<uint8_t>(y, x) =
          ((x + y) / (period / 2)) % 2 ? static_cast<uint8_t>(a) : static_cast<uint8_t>(b);
}

cv::Rect TextureFactory::drawCable(SynthRng& rng, cv::Mat& img) const {
  const bool horizontal = chance(rng, 0.5);
  std::vector<cv::Point> pts;
  const int n = 5;
  for (int i = 0; i <= n; ++i) {
    const double t = static_cast<double>(i) / n;
    if (horizontal)
      pts.emplace_back(static_cast<int>(t * img.cols),
                       static_cast<int>(img.rows * uniform(rng, 0.1, 0.9)));
    else
      pts.emplace_back(static_cast<int>(img.cols * uniform(rng, 0.15, 0.85)),
                       static_cast<int>(t * img.rows));
    if (i > 0) {  // smooth: stay near the previous point
      cv::Point& p = pts.back();
      const cv::Point& q = pts[pts.size() - 2];
      if (horizontal)
        p.y = (p.y + 3 * q.y) / 4;
      else
        p.x = (p.x + 3 * q.x) / 4;
    }
  }
  const int thick = uniformInt(rng, 6, 12);
  const int c = uniformInt(rng, 25, 70);
  cv::polylines(img, pts, false, cv::Scalar(c), thick, cv::LINE_AA);
  cv::polylines(img, pts, false, cv::Scalar(std::min(255, c + 70)), std::max(1, thick / 4),
                cv::LINE_AA);
  for (size_t i = 1; i < pts.size(); ++i) {  // clamps
    const cv::Point m = (pts[i] + pts[i - 1]) / 2;
    cv::rectangle(img, m - cv::Point(thick, thick), m + cv::Point(thick, thick), cv::Scalar(200),
                  cv::FILLED, cv::LINE_AA);
  }
  cv::Rect r = cv::boundingRect(pts);
  r = cv::Rect(r.x - thick - 2, r.y - thick - 2, r.width + 2 * thick + 5, r.height + 2 * thick + 5);
  return r & cv::Rect(0, 0, img.cols, img.rows);
}

cv::Mat TextureFactory::rackPanel(SynthRng& rng, int w, int h,
                                  std::vector<PanelRegion>* regions) const {
  std::vector<PanelRegion> local;
  std::vector<PanelRegion>& reg = regions ? *regions : local;
  reg.clear();
  const int frame_c = uniformInt(rng, 150, 200);
  cv::Mat img(h, w, CV_8U, cv::Scalar(frame_c));
  const int border = uniformInt(rng, 10, 18);
  cv::rectangle(img, cv::Rect(0, 0, w, h), cv::Scalar(50), 3);
  // Rows of drawers/sub-panels of random heights, some split into two columns.
  const cv::Rect inner(border, border, w - 2 * border, h - 2 * border);
  int y = inner.y;
  while (y < inner.br().y - 40) {
    int rh = uniformInt(rng, 120, 420);
    if (inner.br().y - (y + rh) < 100) rh = inner.br().y - y;
    const int cols = chance(rng, 0.35) ? 2 : 1;
    int x = inner.x;
    for (int c = 0; c < cols; ++c) {
      const int cw = cols == 1 ? inner.width
                               : (c == 0 ? uniformInt(rng, inner.width / 3, 2 * inner.width / 3)
                                         : inner.br().x - x);
      const cv::Rect cell(x + 3, y + 3, cw - 6, rh - 6);
      if (cell.width > 16 && cell.height > 16) {
        const bool real = chance(rng, 0.8);
        reg.push_back({real ? "sub_panel" : "drawer", cell, {}});
        if (real) {
          realPatch(rng, cell.width, cell.height).copyTo(img(cell));
        } else {  // plain drawer with latches
          img(cell).setTo(cv::Scalar(uniformInt(rng, 120, 190)));
          for (int k = 0; k < 2; ++k) {
            const cv::Point p(cell.x + cell.width * (k == 0 ? 1 : 3) / 4, cell.y + cell.height / 2);
            cv::rectangle(img, p - cv::Point(14, 8), p + cv::Point(14, 8), cv::Scalar(60),
                          cv::FILLED, cv::LINE_AA);
            cv::rectangle(img, p - cv::Point(10, 4), p + cv::Point(10, 4), cv::Scalar(210),
                          cv::FILLED, cv::LINE_AA);
          }
        }
        cv::rectangle(img, cell, cv::Scalar(35), 3, cv::LINE_AA);  // groove
        if (chance(rng, 0.4)) drawRivets(rng, img, cell);
        const int labels = uniformInt(rng, 0, 2);
        for (int l = 0; l < labels; ++l) {
          const cv::Mat before = img.clone();
          const int text = uniformInt(rng, 9, 16);  // last argument first
          const int ly = cell.y + uniformInt(rng, 10, std::max(11, cell.height - 40));
          const int lx = cell.x + uniformInt(rng, 10, std::max(11, cell.width - 140));
          const cv::Rect r = drawLabel(rng, img, cv::Point(lx, ly), text);
          reg.push_back({"label", r, before(r).clone()});
        }
        if (chance(rng, 0.08)) {
          const cv::Rect strip(cell.x, cell.br().y - 24, cell.width, 18);
          drawStripes(rng, img, strip);
          reg.push_back({"stripe", strip & cv::Rect(0, 0, w, h), {}});
        }
      }
      x += cw;
    }
    y += rh;
  }
  if (chance(rng, 0.5)) {
    const cv::Mat before = img.clone();
    const cv::Rect r = drawCable(rng, img);
    reg.push_back({"cable_run", r, before(r).clone()});
  }
  return img;
}

cv::Mat TextureFactory::endWall(SynthRng& rng, int w, int h) const {
  cv::Mat img = rackPanel(rng, w, h);
  // The ring around the hatch opening: a lighter bulkhead band.
  cv::rectangle(img, cv::Rect(w / 2 - 290, h / 2 - 290, 580, 580), cv::Scalar(185), cv::FILLED,
                cv::LINE_AA);
  for (int k = 0; k < 24; ++k) {
    const double a = 2 * M_PI * k / 24;
    cv::circle(img,
               cv::Point(w / 2 + static_cast<int>(270 * std::cos(a)),
                         h / 2 + static_cast<int>(270 * std::sin(a))),
               4, cv::Scalar(70), cv::FILLED, cv::LINE_AA);
  }
  return img;
}

cv::Mat TextureFactory::plain(SynthRng& rng, int w, int h, int base, double noise) const {
  cv::Mat img(h, w, CV_32F);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      img.at<float>(y, x) = static_cast<float>(base + gaussian(rng, noise));
  cv::GaussianBlur(img, img, cv::Size(0, 0), 1.5);
  cv::Mat out;
  img.convertTo(out, CV_8U);
  return out;
}

cv::Mat TextureFactory::handrail(SynthRng& rng) const {
  // ISS handrails: painted bars (each its own shade) with one or two colour bands, a tape wrap
  // on some, a part number and scuffs, so that two handrails differ, but plain in between.
  cv::Mat img = plain(rng, 256, 16, uniformInt(rng, 110, 175), 3);
  const int bands = uniformInt(rng, 1, 2);
  for (int k = 0; k < bands; ++k) {
    const int x = uniformInt(rng, 6, 240);
    const int grey = chance(rng, 0.5) ? uniformInt(rng, 30, 80) : uniformInt(rng, 200, 245);
    cv::rectangle(img, cv::Rect(x, 0, uniformInt(rng, 4, 16), 16), cv::Scalar(grey),
                  cv::FILLED);  // grey first: last argument first
  }
  if (chance(rng, 0.4)) {                        // tape wrap
    const int grey = uniformInt(rng, 200, 240);  // last argument first
    const int width = uniformInt(rng, 18, 50);
    cv::rectangle(img, cv::Rect(uniformInt(rng, 20, 200), 0, width, 16), cv::Scalar(grey),
                  cv::FILLED);
  }
  if (chance(rng, 0.5)) {
    std::string t(1, static_cast<char>('A' + uniformInt(rng, 0, 25)));
    t += std::to_string(uniformInt(rng, 10, 999));
    const int grey = uniformInt(rng, 60, 90);  // last argument first
    cv::putText(img, t, cv::Point(uniformInt(rng, 10, 190), 12), cv::FONT_HERSHEY_PLAIN, 0.8,
                cv::Scalar(grey), 1, cv::LINE_AA);
  }
  addGrime(rng, img, 8);
  return img;
}

cv::Mat TextureFactory::vent(SynthRng& rng, int w, int h) const {
  // Vents of the JEM: a frame with screws, louvres or a perforated grille of varying pitch, a
  // placard, grime along the slats.
  const int base = uniformInt(rng, 135, 190);
  cv::Mat img(h, w, CV_8U, cv::Scalar(base));
  const int fw = uniformInt(rng, 8, 16);
  cv::rectangle(img, cv::Rect(0, 0, w, h), cv::Scalar(uniformInt(rng, 70, 110)), 4);
  const cv::Rect grille(fw, fw + (chance(rng, 0.4) ? 18 : 0), w - 2 * fw, 0);
  const cv::Rect g(grille.x, grille.y, grille.width, h - fw - grille.y);
  // Slats and holes at a pitch the nav cam resolves (>= 1.6 cm), at moderate contrast.
  const int dark = std::max(20, base - uniformInt(rng, 35, 75));
  if (chance(rng, 0.65)) {  // louvres
    const int pitch = uniformInt(rng, 8, 16), slat = std::max(2, pitch / 2 - uniformInt(rng, 0, 1));
    for (int y = g.y; y + slat < g.br().y; y += pitch)
      cv::rectangle(img, cv::Rect(g.x, y, g.width, slat), cv::Scalar(dark), cv::FILLED,
                    cv::LINE_AA);
  } else {  // perforated grille
    const int pitch = uniformInt(rng, 14, 22), r = std::max(2, pitch / 3);
    const int off = chance(rng, 0.5) ? pitch / 2 : 0;
    for (int y = g.y + pitch / 2, row = 0; y < g.br().y - r; y += pitch, ++row)
      for (int x = g.x + pitch / 2 + (row % 2) * off; x < g.br().x - r; x += pitch)
        cv::circle(img, cv::Point(x, y), r, cv::Scalar(dark), cv::FILLED, cv::LINE_AA);
  }
  cv::rectangle(img, g, cv::Scalar(uniformInt(rng, 60, 100)), 2, cv::LINE_AA);
  drawScrews(rng, img, std::max(4, fw / 2), 3);
  if (grille.y > fw || chance(rng, 0.5)) {
    const int text = uniformInt(rng, 8, 11);  // last argument first
    drawLabel(rng, img, cv::Point(uniformInt(rng, fw + 4, std::max(fw + 5, w / 2)), fw / 2 + 2),
              text);
  }
  addGrime(rng, img, uniform(rng, 4, 14));
  return img;
}

cv::Mat TextureFactory::lightPanel(SynthRng& rng) const {
  // A light panel: a frame (width and shade per instance), a diffuser whose brightness often
  // saturates the camera, a prismatic grid or lamellae on some, a placard and screws on the frame.
  const int w = 240, h = 60;
  const int frame = uniformInt(rng, 5, 12);
  cv::Mat img(h, w, CV_8U, cv::Scalar(uniformInt(rng, 120, 180)));
  const cv::Rect diff(frame, frame, w - 2 * frame, h - 2 * frame);
  const int bright = chance(rng, 0.6) ? 255 : uniformInt(rng, 205, 250);
  img(diff).setTo(cv::Scalar(bright));
  const int pattern = uniformInt(rng, 0, 2);
  const int pc = std::max(0, bright - uniformInt(rng, 12, 40));
  if (pattern == 1) {
    const int pitch = uniformInt(rng, 10, 24);
    for (int x = diff.x + pitch; x < diff.br().x; x += pitch)
      cv::line(img, cv::Point(x, diff.y), cv::Point(x, diff.br().y - 1), cv::Scalar(pc), 1);
  } else if (pattern == 2) {
    const int pitch = uniformInt(rng, 6, 12);
    for (int x = diff.x + pitch; x < diff.br().x; x += pitch)
      cv::line(img, cv::Point(x, diff.y), cv::Point(x, diff.br().y - 1), cv::Scalar(pc), 1);
    for (int y = diff.y + pitch; y < diff.br().y; y += pitch)
      cv::line(img, cv::Point(diff.x, y), cv::Point(diff.br().x - 1, y), cv::Scalar(pc), 1);
  }
  cv::rectangle(img, diff, cv::Scalar(uniformInt(rng, 60, 110)), 2, cv::LINE_AA);
  drawScrews(rng, img, frame / 2, std::max(1, frame / 3));
  if (chance(rng, 0.5)) drawLabel(rng, img, cv::Point(uniformInt(rng, 20, 160), h - frame - 1), 6);
  return img;
}

namespace {

// A filled rectangle with corners rounded to `radius` (the JEM hatchway's shape).
void fillRoundedRect(cv::Mat& img, const cv::Rect& r, int radius, int grey) {
  const cv::Scalar c(grey);
  cv::rectangle(img, cv::Rect(r.x + radius, r.y, r.width - 2 * radius, r.height), c, cv::FILLED);
  cv::rectangle(img, cv::Rect(r.x, r.y + radius, r.width, r.height - 2 * radius), c, cv::FILLED);
  for (const cv::Point& p :
       {cv::Point(r.x + radius, r.y + radius), cv::Point(r.br().x - 1 - radius, r.y + radius),
        cv::Point(r.x + radius, r.br().y - 1 - radius),
        cv::Point(r.br().x - 1 - radius, r.br().y - 1 - radius)})
    cv::circle(img, p, radius, c, cv::FILLED, cv::LINE_AA);
}

// The next module seen through the open hatch: dim, cluttered, with a lamp and its own hatch.
void drawFarModule(SynthRng& rng, cv::Mat& img, const cv::Rect& r) {
  cv::Mat far(r.size(), CV_8U, cv::Scalar(uniformInt(rng, 90, 130)));
  for (int k = 0; k < 28; ++k) {
    const int w = uniformInt(rng, 8, far.cols / 3);  // one draw per statement
    const int h = uniformInt(rng, 8, far.rows / 3);
    const int x = uniformInt(rng, 0, far.cols - w);
    const int y = uniformInt(rng, 0, far.rows - h);
    far(cv::Rect(x, y, w, h)).setTo(cv::Scalar(uniformInt(rng, 40, 220)));
  }
  const int cx = far.cols / 2 + uniformInt(rng, -10, 10);
  const int cy = far.rows / 2 + uniformInt(rng, -10, 10);
  const int s = far.cols / 4;
  cv::rectangle(far, cv::Rect(cx - s / 2, cy - s / 2, s, s), cv::Scalar(225), 4, cv::LINE_AA);
  const int lx = uniformInt(rng, 15, far.cols - 15);  // a lamp
  const int ly = uniformInt(rng, 10, far.rows / 3);
  const int lr = uniformInt(rng, 6, 12);
  cv::circle(far, cv::Point(lx, ly), lr, cv::Scalar(255), cv::FILLED, cv::LINE_AA);
  cv::GaussianBlur(far, far, cv::Size(0, 0), 1.6);
  cv::Mat mask(r.size(), CV_8U, cv::Scalar(0));
  fillRoundedRect(mask, cv::Rect(0, 0, r.width, r.height), r.width / 6, 255);
  far.copyTo(img(r), mask);
}

}  // namespace

cv::Mat TextureFactory::hatch(SynthRng& rng) const {
  // An open JEM hatchway, as in the real navigation-camera images: a rounded-square frame with
  // a dark seal, latches on its lip, the light walls of the vestibule narrowing to the next
  // module's hatch, and that module seen dimly through it. The scene's generator gives the
  // base grey and the placard's draws as before; the rest comes from a generator of its own.
  const int base = uniformInt(rng, 160, 185);
  SynthRng own(0x4A7C4ULL + static_cast<uint64_t>(base));
  cv::Mat img(500, 500, CV_8U, cv::Scalar(base));
  fillRoundedRect(img, cv::Rect(4, 4, 492, 492), 90, uniformInt(own, 45, 70));      // seal
  fillRoundedRect(img, cv::Rect(26, 26, 448, 448), 72, uniformInt(own, 205, 225));  // lip
  // The vestibule: lighter at the top, where the module's lamps shine in.
  cv::Mat tunnel(420, 420, CV_8U);
  const int top = uniformInt(own, 215, 240);
  const int bottom = uniformInt(own, 160, 190);
  for (int y = 0; y < tunnel.rows; ++y)
    tunnel.row(y).setTo(cv::Scalar(top + (bottom - top) * y / (tunnel.rows - 1)));
  cv::Mat mask(tunnel.size(), CV_8U, cv::Scalar(0));
  fillRoundedRect(mask, cv::Rect(0, 0, 420, 420), 62, 255);
  const cv::Rect inner(40, 40, 420, 420);
  tunnel.copyTo(img(inner), mask);
  const int fx = 150 + uniformInt(own, -20, 20);
  const int fy = 150 + uniformInt(own, -20, 20);
  const cv::Rect far(fx, fy, 200, 200);
  for (const auto& [a, b] :
       {std::pair{inner.tl(), far.tl()},
        std::pair{cv::Point(inner.br().x, inner.y), cv::Point(far.br().x, far.y)},
        std::pair{cv::Point(inner.x, inner.br().y), cv::Point(far.x, far.br().y)},
        std::pair{inner.br(), far.br()}})
    cv::line(img, a + (b - a) / 5, b, cv::Scalar(bottom - 25), 2, cv::LINE_AA);  // tunnel edges
  fillRoundedRect(img, far + cv::Size(16, 16) - cv::Point(8, 8), 40, uniformInt(own, 30, 55));
  drawFarModule(own, img, far);
  for (int k = 0; k < 12; ++k) {  // latches and bolts on the lip
    const double a = 2 * M_PI * (k + uniform(own, -0.15, 0.15)) / 12;
    const cv::Point p(250 + static_cast<int>(222 * std::clamp(1.4 * std::cos(a), -1.0, 1.0)),
                      250 + static_cast<int>(222 * std::clamp(1.4 * std::sin(a), -1.0, 1.0)));
    cv::rectangle(img, cv::Rect(p.x - 7, p.y - 5, 14, 10), cv::Scalar(uniformInt(own, 40, 90)),
                  cv::FILLED, cv::LINE_AA);
  }
  drawLabel(rng, img, cv::Point(160, 400), 14);
  return img;
}

cv::Mat TextureFactory::dock(SynthRng& rng) const {
  cv::Mat img(175, 250, CV_8U, cv::Scalar(uniformInt(rng, 165, 190)));
  cv::rectangle(img, cv::Rect(0, 0, 250, 175), cv::Scalar(70), 5);
  // Two berths and an AR tag pattern (black/white blocks, as the dock's AR markers).
  for (int b = 0; b < 2; ++b)
    cv::rectangle(img, cv::Rect(20 + b * 120, 100, 90, 55), cv::Scalar(95), cv::FILLED);
  SynthRng tag(1234);  // the dock's tag is fixed
  const cv::Rect t(85, 12, 80, 80);
  img(t).setTo(cv::Scalar(20));
  for (int y = 1; y < 5; ++y)
    for (int x = 1; x < 5; ++x)
      if (chance(tag, 0.5))
        img(cv::Rect(t.x + x * 13 + 1, t.y + y * 13 + 1, 13, 13)).setTo(cv::Scalar(235));
  return img;
}

cv::Mat TextureFactory::sign(SynthRng& rng) const {
  // Placards: each with its own text, serial number, border and pictogram.
  const int bg = chance(rng, 0.3) ? uniformInt(rng, 30, 70) : uniformInt(rng, 190, 240);
  const int ink = bg < 128 ? uniformInt(rng, 200, 240) : uniformInt(rng, 10, 45);
  cv::Mat img(60, 125, CV_8U, cv::Scalar(bg));
  cv::rectangle(img, cv::Rect(0, 0, 125, 60), cv::Scalar(ink), uniformInt(rng, 1, 4));
  static const char* texts[] = {"JEM",     "EXIT",  "FIRE EXT", "PBA",   "CAUTION",  "NO STOW",
                                "KIBO",    "PFE",   "SMOKE",    "ECLSS", "HANDHOLD", "GROUND",
                                "STOWAGE", "PANEL", "WARNING",  "AIR",   "DANGER",   "CREW"};
  const std::string t = texts[uniformInt(rng, 0, static_cast<int>(std::size(texts)) - 1)];
  const bool icon = chance(rng, 0.5);
  const int x0 = icon ? 34 : 8;
  if (icon) {  // pictogram: triangle, circle or arrow
    const int k = uniformInt(rng, 0, 2);
    if (k == 0) {
      const std::vector<cv::Point> tri = {{16, 8}, {4, 30}, {28, 30}};
      cv::fillPoly(img, std::vector<std::vector<cv::Point>>{tri}, cv::Scalar(ink), cv::LINE_AA);
    } else if (k == 1) {
      cv::circle(img, cv::Point(16, 20), 11, cv::Scalar(ink), 3, cv::LINE_AA);
    } else {
      cv::arrowedLine(img, cv::Point(4, 20), cv::Point(28, 20), cv::Scalar(ink), 3, cv::LINE_AA, 0,
                      0.4);
    }
  }
  int base = 0;
  const cv::Size ts = cv::getTextSize(t, cv::FONT_HERSHEY_DUPLEX, 0.9, 2, &base);
  const double s = std::min(0.9, 0.9 * (117.0 - x0) / ts.width);
  cv::putText(img, t, cv::Point(x0, 30), cv::FONT_HERSHEY_DUPLEX, s, cv::Scalar(ink), 2,
              cv::LINE_AA);
  std::string serial(1, static_cast<char>('A' + uniformInt(rng, 0, 25)));
  serial += std::to_string(uniformInt(rng, 100, 99999));
  cv::putText(img, serial, cv::Point(uniformInt(rng, 6, 40), 50), cv::FONT_HERSHEY_PLAIN, 0.9,
              cv::Scalar(ink), 1, cv::LINE_AA);
  return img;
}

cv::Mat TextureFactory::fabric(SynthRng& rng, int w, int h, int base) const {
  cv::Mat img = plain(rng, w, h, base, 6);
  // Weave-like seams.
  for (int x = uniformInt(rng, 20, 50); x < w; x += uniformInt(rng, 60, 140))
    cv::line(img, cv::Point(x, 0), cv::Point(x, h), cv::Scalar(base - 25), 1, cv::LINE_AA);
  return img;
}

cv::Mat TextureFactory::cargoBag(SynthRng& rng, int w, int h) const {
  // Cargo transfer bag: fabric, straps, a large printed card, a barcode, labels and a printed
  // photo-like patch: many features, all of which move with the bag.
  cv::Mat img = fabric(rng, w, h, uniformInt(rng, 175, 215));
  const int strap = uniformInt(rng, 40, 80);
  for (int k = 1; k <= 2; ++k)
    cv::rectangle(img, cv::Rect(w * k / 3 - 12, 0, 24, h), cv::Scalar(strap), cv::FILLED);
  cv::rectangle(img, cv::Rect(0, h / 2 - 10, w, 20), cv::Scalar(strap + 10), cv::FILLED);
  const cv::Rect patch(w / 8, h / 8, w / 3, h / 3);
  realPatch(rng, patch.width, patch.height).copyTo(img(patch));
  cv::rectangle(img, patch, cv::Scalar(30), 2);
  // Barcode.
  const cv::Rect bc(w / 2 + 20, h / 8, w / 3, h / 6);
  img(bc).setTo(cv::Scalar(240));
  for (int x = bc.x + 6; x < bc.br().x - 6;) {
    const int bw = uniformInt(rng, 1, 4);
    cv::rectangle(img, cv::Rect(x, bc.y + 5, bw, bc.height - 10), cv::Scalar(15), cv::FILLED);
    x += bw + uniformInt(rng, 1, 4);
  }
  for (int l = 0; l < 4; ++l) {
    const int text = uniformInt(rng, 8, 13);  // last argument first
    const int y = uniformInt(rng, h / 2, h - 40);
    drawLabel(rng, img, cv::Point(uniformInt(rng, 10, w - 150), y), text);
  }
  drawRivets(rng, img, cv::Rect(0, 0, w, h));
  return img;
}

cv::Mat TextureFactory::stowage(SynthRng& rng, int w, int h) const {
  cv::Mat img = fabric(rng, w, h, uniformInt(rng, 140, 200));
  const int strap = uniformInt(rng, 50, 90);
  cv::rectangle(img, cv::Rect(0, h / 3, w, 18), cv::Scalar(strap), cv::FILLED);
  cv::rectangle(img, cv::Rect(0, 2 * h / 3, w, 18), cv::Scalar(strap), cv::FILLED);
  if (chance(rng, 0.7)) drawLabel(rng, img, cv::Point(w / 4, h / 3 + 30), 14);
  return img;
}

cv::Mat TextureFactory::laptopScreen(SynthRng& rng) const {
  cv::Mat img(110, 170, CV_8U, cv::Scalar(25));
  cv::rectangle(img, cv::Rect(0, 0, 170, 110), cv::Scalar(70), 5);
  for (int wdw = 0; wdw < 3; ++wdw) {
    const int rh = uniformInt(rng, 30, 50);  // last argument first
    const int rw = uniformInt(rng, 40, 80);
    const int ry = uniformInt(rng, 8, 50);
    const cv::Rect r(uniformInt(rng, 8, 80), ry, rw, rh);
    const cv::Rect rr = r & cv::Rect(6, 6, 158, 98);
    img(rr).setTo(cv::Scalar(uniformInt(rng, 120, 220)));
    for (int y = rr.y + 8; y < rr.br().y - 3; y += 6)
      cv::line(img, cv::Point(rr.x + 4, y), cv::Point(rr.x + uniformInt(rng, 8, rr.width - 4), y),
               cv::Scalar(90), 1);
  }
  return img;
}

cv::Mat TextureFactory::laptopBase(SynthRng& rng) const {
  cv::Mat img = plain(rng, 170, 120, 60, 4);
  for (int y = 20; y < 80; y += 9)
    for (int x = 15; x < 155; x += 10)
      cv::rectangle(img, cv::Rect(x, y, 8, 7), cv::Scalar(48), cv::FILLED);
  return img;
}

cv::Mat TextureFactory::flag() const {
  // A US-style flag: 13 stripes and a starred canton at the top left (so that "upside down" is
  // visible and keeps matching).
  const int w = 190, h = 100;
  cv::Mat img(h, w, CV_8U);
  for (int y = 0; y < h; ++y) {
    const int stripe = y * 13 / h;
    img.row(y).setTo(cv::Scalar(stripe % 2 ? 235 : 70));
  }
  const cv::Rect canton(0, 0, w * 2 / 5, h * 7 / 13);
  img(canton).setTo(cv::Scalar(40));
  for (int r = 0; r < 9; ++r)
    for (int c = 0; c < (r % 2 ? 5 : 6); ++c)
      cv::circle(img, cv::Point(6 + c * 12 + (r % 2) * 6, 4 + r * 6), 1, cv::Scalar(240),
                 cv::FILLED, cv::LINE_AA);
  cv::rectangle(img, cv::Rect(0, 0, w, h), cv::Scalar(120), 1);
  return img;
}

}  // namespace semloc
