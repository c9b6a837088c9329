#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <regex>

#include "report/sample_report.h"
#include "report/xml_check.h"
#include "semloc/report/html_report.h"
#include "semloc/report/svg_plot.h"
#include "semloc/util/atomic_file.h"
#include "semloc/util/error.h"
#include "support/cli.h"
#include "support/test_paths.h"

namespace semloc {
namespace {

namespace fs = std::filesystem;

const std::vector<std::string> kVoid = {"meta", "img", "br", "hr", "link"};

std::vector<uint8_t> base64Decode(const std::string& s) {
  static const std::string a = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::vector<uint8_t> out;
  uint32_t v = 0;
  int bits = 0;
  for (char c : s) {
    if (c == '=') break;
    const size_t k = a.find(c);
    if (k == std::string::npos) return {};
    v = (v << 6) | static_cast<uint32_t>(k);
    bits += 6;
    if (bits >= 8) {
      bits -= 8;
      out.push_back(static_cast<uint8_t>((v >> bits) & 0xff));
    }
  }
  return out;
}

TEST(HtmlReport, Base64KnownVectors) {
  // RFC 4648, section 10.
  EXPECT_EQ(base64Encode(std::string_view("")), "");
  EXPECT_EQ(base64Encode(std::string_view("f")), "Zg==");
  EXPECT_EQ(base64Encode(std::string_view("fo")), "Zm8=");
  EXPECT_EQ(base64Encode(std::string_view("foo")), "Zm9v");
  EXPECT_EQ(base64Encode(std::string_view("foob")), "Zm9vYg==");
  EXPECT_EQ(base64Encode(std::string_view("fooba")), "Zm9vYmE=");
  EXPECT_EQ(base64Encode(std::string_view("foobar")), "Zm9vYmFy");
  EXPECT_EQ(base64Encode(std::vector<uint8_t>{0xff, 0x00}), "/wA=");
  EXPECT_EQ(base64Encode(std::vector<uint8_t>{0xfb, 0xff, 0xbf}), "+/+/");
}

TEST(HtmlReport, TableCellsBestAndMissing) {
  Table t;
  t.title = "APE <m>";
  t.columns = {"baseline", "semantic", "baseline", "semantic"};
  t.groups = {"max", "max", "median", "median"};
  t.addRow("td_yaw", {0.5123, 0.25, 0.01, std::numeric_limits<double>::quiet_NaN()});
  t.markBest(true);
  const std::string h = tableToHtml(t);
  EXPECT_EQ(test::checkMarkup(h), "");
  EXPECT_NE(h.find("<caption>APE &lt;m&gt;</caption>"), std::string::npos);
  EXPECT_NE(h.find("<th colspan=\"2\">max</th><th colspan=\"2\">median</th>"), std::string::npos);
  EXPECT_NE(h.find("<td class=\"num\">0.5123</td>"), std::string::npos);
  EXPECT_NE(h.find("<td class=\"num best\">0.25</td>"), std::string::npos);
  EXPECT_NE(h.find("<td class=\"num missing\">-</td>"), std::string::npos);
  // One finite value in the median group: nothing marked there.
  EXPECT_NE(h.find("<td class=\"num\">0.01</td>"), std::string::npos);
}

TEST(HtmlReport, SelfContainedWithTheTablesNumbers) {
  const HtmlReport r = test::sampleReport(7, /*full=*/true);
  const std::string h = r.html();
  EXPECT_EQ(test::checkMarkup(h, kVoid), "");
  EXPECT_EQ(h.find("http:"), std::string::npos);
  EXPECT_EQ(h.find("https:"), std::string::npos);
  EXPECT_EQ(h.find("<script"), std::string::npos);
  EXPECT_EQ(h.find("<link"), std::string::npos);
  const std::regex src("src=\"([^\"]{0,11})");
  size_t images = 0;
  for (auto it = std::sregex_iterator(h.begin(), h.end(), src); it != std::sregex_iterator();
       ++it, ++images)
    EXPECT_EQ((*it)[1].str(), "data:image/");
  EXPECT_EQ(images, 1u);
  const std::regex url("url\\(([^)]*)\\)");
  for (auto it = std::sregex_iterator(h.begin(), h.end(), url); it != std::sregex_iterator(); ++it)
    EXPECT_EQ((*it)[1].str().rfind("#", 0), 0u) << (*it)[1];  // only in-document references
  // Inputs escaped, sections and figures present.
  EXPECT_NE(h.find("semloc demo --quick --out &lt;dir&gt; &amp; &#39;quoted&#39;"),
            std::string::npos);
  EXPECT_NE(h.find("Made-up numbers for a look at the layout: &lt;b&gt;not&lt;/b&gt;"),
            std::string::npos);
  EXPECT_NE(h.find("<h2 id=\"section-2\">Relative pose</h2>"), std::string::npos);
  EXPECT_NE(h.find("<a href=\"#section-1\">Localization</a>"), std::string::npos);
  size_t figures = 0;
  for (size_t p = h.find("<figure>"); p != std::string::npos; p = h.find("<figure>", p + 1))
    ++figures;
  EXPECT_EQ(figures, 7u);
  EXPECT_EQ(h, test::sampleReport(7, true).html());  // deterministic
}

TEST(HtmlReport, ContainsEveryTableNumberAndADecodablePng) {
  Table t;
  t.title = "Success rate";
  t.columns = {"baseline", "semantic"};
  t.addRow("td_yaw", {0.625, 0.875});
  t.addRow("iva_kibo_rot", {0.3333, 0.9512});
  t.markBest(false);
  HtmlReport r("numbers");
  r.addTable(t);
  cv::Mat img(17, 23, CV_8UC3, cv::Scalar(10, 200, 30));
  img.at<cv::Vec3b>(3, 4) = cv::Vec3b(255, 0, 0);
  r.addImage(img, "an image");
  const std::string h = r.html();
  for (const auto& row : t.cells)
    for (const auto& cell : row) EXPECT_NE(h.find(">" + cell.text + "</td>"), std::string::npos);
  EXPECT_NE(h.find("<td class=\"num best\">0.9512</td>"), std::string::npos);
  const std::string marker = "data:image/png;base64,";
  const size_t p = h.find(marker);
  ASSERT_NE(p, std::string::npos);
  const size_t e = h.find('"', p);
  const std::vector<uint8_t> png = base64Decode(h.substr(p + marker.size(), e - p - marker.size()));
  const cv::Mat back = cv::imdecode(png, cv::IMREAD_COLOR);
  ASSERT_FALSE(back.empty());
  EXPECT_EQ(back.size(), img.size());
  EXPECT_EQ(cv::norm(back, img, cv::NORM_INF), 0.0);

  test::TempDir dir;
  r.write(dir / "r.html");
  EXPECT_EQ(readFile(dir / "r.html"), h);
  EXPECT_FALSE(fs::exists(dir / "r.html.tmp"));
}

TEST(HtmlReport, RejectsFiguresThatAreNotSelfContained) {
  HtmlReport r("x");
  EXPECT_THROW(r.addSvg("<div>not svg</div>"), OptionError);
  EXPECT_THROW(r.addSvg("<svg><script>alert(1)</script></svg>"), OptionError);
  EXPECT_THROW(r.addSvg("<svg><image href=\"https://example.org/a.png\"/></svg>"), OptionError);
  EXPECT_THROW(r.addImage(cv::Mat()), OptionError);
  EXPECT_THROW(r.addSection("x", 4), OptionError);
  EXPECT_NO_THROW(r.addSvg("  <svg xmlns=\"http://www.w3.org/2000/svg\"></svg>"));
  EXPECT_EQ(r.html().find("http"), std::string::npos);  // the namespace is dropped inline
}

bool haveChromium() { return fs::exists("/usr/bin/chromium") || std::getenv("CHROMIUM"); }

int runCheck(const fs::path& html, const fs::path& png, std::string* output) {
  const test::CliResult r = test::checkReport(html, png, "1200,2600");
  *output += r.output;
  return r.code;
}

TEST(HtmlReportChromium, RendersWithoutConsoleErrors) {
  if (!haveChromium())
    GTEST_SKIP() << "skipped: chromium not installed (/usr/bin/chromium; apt-get install chromium)";
  test::TempDir dir;
  test::sampleReport(7, false).write(dir / "report.html");
  std::string out;
  EXPECT_EQ(runCheck(dir / "report.html", dir / "shot.png", &out), 0) << out;
  const cv::Mat shot = cv::imread((dir / "shot.png").string());
  ASSERT_FALSE(shot.empty()) << out;
  EXPECT_EQ(shot.cols, 1200);
  // The page is not blank: the screenshot has dark (text) and light pixels.
  double lo, hi;
  cv::Mat gray;
  cv::cvtColor(shot, gray, cv::COLOR_BGR2GRAY);
  cv::minMaxLoc(gray, &lo, &hi);
  EXPECT_LT(lo, 80);
  EXPECT_GT(hi, 200);
}

TEST(HtmlReportChromium, DetectsAScriptError) {
  if (!haveChromium())
    GTEST_SKIP() << "skipped: chromium not installed (/usr/bin/chromium; apt-get install chromium)";
  test::TempDir dir;
  writeFileAtomic(
      dir / "bad.html",
      "<!DOCTYPE html><html><body><p>x</p><script>notDefined();</script></body></html>");
  std::string out;
  EXPECT_EQ(runCheck(dir / "bad.html", dir / "shot.png", &out), 1) << out;
  EXPECT_NE(out.find("notDefined"), std::string::npos) << out;
}

// Writes the full sample report for a look in a browser:
//   build/tests/semloc_tests --gtest_also_run_disabled_tests
//     --gtest_filter='HtmlReport.DISABLED_WriteSample'
// to $SEMLOC_SAMPLE_REPORT (default /tmp/semloc_sample_report.html).
TEST(HtmlReport, DISABLED_WriteSample) {
  const char* env = std::getenv("SEMLOC_SAMPLE_REPORT");
  const fs::path path = env ? env : "/tmp/semloc_sample_report.html";
  test::sampleReport(7, true).write(path);
  std::cout << "wrote " << path << "\n";
}

}  // namespace
}  // namespace semloc
