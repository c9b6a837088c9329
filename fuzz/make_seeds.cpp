// Writes the binary seed corpora: a tiny hand-made map (two frames, three keypoints each, one
// landmark, float or binary descriptors) as a whole file (map_file/) and as its bare payload
// (map_payload/), the same as Astrobee sparse maps (astrobee_map/: SURF, and ORGBRISK with a
// tiny DBoW2 vocabulary), a 16x12 gray image as PNG and JPEG (image_header/), and a tiny COLMAP
// model, text and binary, its three files joined as fuzz_colmap.h reads them (colmap_text/,
// colmap_binary/).
// Usage: fuzz_make_seeds CORPUS_ROOT
#include <cstdio>
#include <filesystem>
#include <string>

#include "fuzz_colmap.h"
#include "semloc/io/colmap_model.h"
#include "semloc/map/astrobee_map.h"
#include "semloc/map/map.pb.h"
#include "semloc/map/map_file.h"
#include "semloc/util/atomic_file.h"

namespace {

semloc::SparseMap tinyMap(bool binary) {
  semloc::SparseMap m;
  m.camera.width = 64;
  m.camera.height = 48;
  m.camera.fx = m.camera.fy = 50;
  m.camera.cx = 31.5;
  m.camera.cy = 23.5;
  if (binary) m.descriptor_norm = cv::NORM_HAMMING;
  for (int f = 0; f < 2; ++f) {
    semloc::MapFrame fr;
    fr.name = "gray/" + std::to_string(f) + ".png";
    fr.timestamp_ns = f * 100;
    fr.T_world_cam.translation() = Eigen::Vector3d(0.1 * f, 0, 0);
    fr.descriptors = cv::Mat(3, 8, binary ? CV_8U : CV_32F);
    for (int i = 0; i < 3; ++i) {
      fr.keypoints.emplace_back(cv::Point2f(10.f + 10 * i, 20.f + f), 3.f);
      for (int j = 0; j < 8; ++j) {
        if (binary)
          fr.descriptors.at<uint8_t>(i, j) = static_cast<uint8_t>(37 * i + 11 * j + f);
        else
          fr.descriptors.at<float>(i, j) = 0.25f * (i + j);
      }
    }
    fr.labels = {0, uint64_t{1} << 1, uint64_t{1} << 6};
    fr.landmark = {-1, 0, -1};
    m.frames.push_back(fr);
  }
  semloc::Landmark l;
  l.position = {0.05, 0.1, 2.0};
  l.class_id = 1;
  l.vote_share = 1.0f;
  l.observations = {{0, 1}, {1, 1}};
  m.landmarks.push_back(l);
  semloc::VocabularyOptions o;
  o.branching = 2;
  o.depth = 2;
  m.vocabulary = semloc::VocabularyTree::train(
      {m.frames[0].descriptors, m.frames[1].descriptors},
      binary ? semloc::DescriptorType::kBinary : semloc::DescriptorType::kFloat, o);
  m.rebuildDatabase();
  return m;
}

// The tiny map as an Astrobee map: float descriptors as SURF, binary ones as ORGBRISK with a
// two-word DBoW2 vocabulary (so that the vocabulary messages are reached too).
semloc::AstrobeeMap tinyAstrobeeMap(bool binary) {
  semloc::SparseMap m = tinyMap(binary);
  m.extractor.name = binary ? semloc::astrobeeExtractorName("ORGBRISK") : "surf";
  if (binary) m.build = {{"astrobee", {{"detector", "ORGBRISK"}, {"histogram_equalization", 1}}}};
  semloc::AstrobeeMap a = semloc::mapToAstrobee(m, "tiny");
  if (binary) {
    semloc::AstrobeeVocabulary v;
    v.k = 2;
    v.l = 1;
    v.nodes = {{1, 0, 0.5, std::string(8, 'a')}, {2, 0, 0.5, std::string(8, 'b')}};
    v.words = {{0, 1}, {1, 2}};
    v.num_entries = 2;
    v.inverted_index = {{0, 0, 0.25}, {1, 1, 0.75}};
    a.vocab_db = semloc::AstrobeeMap::kBinaryDb;
    a.vocabulary = v;
  }
  return a;
}

// A tiny COLMAP model: one camera, two images seeing one point (each with an unmatched 2D point).
semloc::ColmapModel tinyColmap() {
  semloc::ColmapModel m;
  m.cameras[1] = {1, "SIMPLE_RADIAL", 64, 48, {50, 32, 24, 0.01}};
  for (uint32_t id : {1u, 2u}) {
    semloc::ColmapImage im;
    im.id = id;
    im.t_cam_world = Eigen::Vector3d(-0.1 * id, 0, 0);
    im.camera_id = 1;
    im.name = "gray/" + std::to_string(id) + ".png";
    im.points = {{10.5, 20.5, 7}, {30, 40, -1}};
    m.images[id] = im;
  }
  semloc::ColmapPoint3D p;
  p.id = 7;
  p.xyz = {0.05, 0.1, 2.0};
  p.error = 0.5;
  p.track = {{1, 0}, {2, 0}};
  m.points[7] = p;
  return m;
}

// The three files of a COLMAP model folder as one fuzz input (fuzz_colmap.h).
std::string joinedColmap(const std::filesystem::path& dir, const std::string& ext) {
  std::string out;
  for (const char* name : {"cameras", "images", "points3D"}) {
    if (!out.empty()) out += semloc::fuzz::kColmapSplit;
    out += semloc::readFile(dir / (name + ext));
  }
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: %s CORPUS_ROOT\n", argv[0]);
    return 2;
  }
  const std::filesystem::path root = argv[1];
  for (const bool binary : {false, true}) {
    const std::string name = binary ? "tiny_binary" : "tiny_float";
    const std::string bytes = semloc::serializeMap(tinyMap(binary));
    semloc::proto::MapFile f;
    if (!f.ParseFromString(bytes)) return 1;
    semloc::writeFileAtomic(root / "map_file" / (name + ".map"), bytes);
    semloc::writeFileAtomic(root / "map_payload" / (name + ".payload"), f.payload());
    semloc::writeAstrobeeMap(root / "astrobee_map" / (name + ".map"), tinyAstrobeeMap(binary));
  }
  cv::Mat image(12, 16, CV_8U);
  for (int y = 0; y < image.rows; ++y)
    for (int x = 0; x < image.cols; ++x)
      image.at<uint8_t>(y, x) = static_cast<uint8_t>(13 * x + 7 * y);
  semloc::writeImageAtomic(root / "image_header" / "small.png", image);
  semloc::writeImageAtomic(root / "image_header" / "small.jpg", image);
  const auto scratch = semloc::fuzz::scratchDir();
  semloc::writeColmapText(scratch / "txt", tinyColmap());
  semloc::writeColmapBinary(scratch / "bin", tinyColmap());
  semloc::writeFileAtomic(root / "colmap_text" / "tiny.txt", joinedColmap(scratch / "txt", ".txt"));
  semloc::writeFileAtomic(root / "colmap_binary" / "tiny.bin",
                          joinedColmap(scratch / "bin", ".bin"));
  std::filesystem::remove_all(scratch);
  return 0;
}
