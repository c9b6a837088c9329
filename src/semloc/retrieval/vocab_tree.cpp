#include "semloc/retrieval/vocab_tree.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstring>
#include <deque>
#include <limits>
#include <numeric>

#include "semloc/util/error.h"
#include "semloc/util/random.h"

namespace semloc {

namespace {

// Distance between two descriptor rows: squared L2 (float) or Hamming (binary).
inline double rowDistance(const uint8_t* a, const uint8_t* b, int bytes, DescriptorType type) {
  if (type == DescriptorType::kFloat) {
    const float* fa = reinterpret_cast<const float*>(a);
    const float* fb = reinterpret_cast<const float*>(b);
    const int n = bytes / 4;
    float d = 0;
    for (int i = 0; i < n; ++i) {
      const float e = fa[i] - fb[i];
      d += e * e;
    }
    return d;
  }
  int d = 0;
  int i = 0;
  for (; i + 8 <= bytes; i += 8) {
    uint64_t x, y;
    std::memcpy(&x, a + i, 8);
    std::memcpy(&y, b + i, 8);
    d += std::popcount(x ^ y);
  }
  for (; i < bytes; ++i) d += std::popcount(static_cast<unsigned>(a[i] ^ b[i]));
  return d;
}

int rowBytes(const cv::Mat& m) { return static_cast<int>(m.cols * m.elemSize()); }

// k-means on the rows `idx` of `data`; writes k centroids (rows of `centers`) and returns the
// assignment of every index. k-means++ seeding.
std::vector<int> kmeans(const cv::Mat& data, const std::vector<int>& idx, int k, int iterations,
                        DescriptorType type, SplitMix64& rng, cv::Mat& centers) {
  const int bytes = rowBytes(data);
  const size_t n = idx.size();
  centers.create(k, data.cols, data.type());
  // k-means++.
  std::vector<double> d2(n, std::numeric_limits<double>::infinity());
  size_t first = rng.uniformIndex(n);
  data.row(idx[first]).copyTo(centers.row(0));
  for (int c = 1; c < k; ++c) {
    double total = 0;
    for (size_t i = 0; i < n; ++i) {
      const double d = rowDistance(data.ptr(idx[i]), centers.ptr(c - 1), bytes, type);
      d2[i] = std::min(d2[i], type == DescriptorType::kFloat ? d : d * d);
      total += d2[i];
    }
    size_t pick = 0;
    if (total > 0) {
      double r = rng.uniform01() * total;
      for (pick = 0; pick + 1 < n; ++pick) {
        r -= d2[pick];
        if (r <= 0) break;
      }
    } else {
      pick = rng.uniformIndex(n);
    }
    data.row(idx[pick]).copyTo(centers.row(c));
  }
  std::vector<int> assign(n, -1);
  std::vector<double> sums;
  std::vector<int> counts(k);
  for (int it = 0; it < iterations; ++it) {
    bool changed = false;
    for (size_t i = 0; i < n; ++i) {
      int best = 0;
      double best_d = std::numeric_limits<double>::infinity();
      for (int c = 0; c < k; ++c) {
        const double d = rowDistance(data.ptr(idx[i]), centers.ptr(c), bytes, type);
        if (d < best_d) {
          best_d = d;
          best = c;
        }
      }
      if (assign[i] != best) {
        assign[i] = best;
        changed = true;
      }
    }
    if (!changed) break;
    // Update.
    std::fill(counts.begin(), counts.end(), 0);
    if (type == DescriptorType::kFloat) {
      sums.assign(static_cast<size_t>(k) * data.cols, 0.0);
      for (size_t i = 0; i < n; ++i) {
        const float* f = data.ptr<float>(idx[i]);
        double* s = &sums[static_cast<size_t>(assign[i]) * data.cols];
        for (int j = 0; j < data.cols; ++j) s[j] += f[j];
        ++counts[assign[i]];
      }
      for (int c = 0; c < k; ++c) {
        if (counts[c] == 0) continue;
        float* out = centers.ptr<float>(c);
        for (int j = 0; j < data.cols; ++j)
          out[j] = static_cast<float>(sums[static_cast<size_t>(c) * data.cols + j] / counts[c]);
      }
    } else {
      const int bits = bytes * 8;
      sums.assign(static_cast<size_t>(k) * bits, 0.0);
      for (size_t i = 0; i < n; ++i) {
        const uint8_t* b = data.ptr(idx[i]);
        double* s = &sums[static_cast<size_t>(assign[i]) * bits];
        for (int j = 0; j < bits; ++j) s[j] += (b[j >> 3] >> (7 - (j & 7))) & 1;
        ++counts[assign[i]];
      }
      for (int c = 0; c < k; ++c) {
        if (counts[c] == 0) continue;
        uint8_t* out = centers.ptr(c);
        std::memset(out, 0, bytes);
        for (int j = 0; j < bits; ++j)
          if (2 * sums[static_cast<size_t>(c) * bits + j] > counts[c])
            out[j >> 3] |= static_cast<uint8_t>(1u << (7 - (j & 7)));
      }
    }
  }
  return assign;
}

}  // namespace

double l1Score(const BowVector& a, const BowVector& b) {
  double s = 0;
  size_t i = 0, j = 0;
  while (i < a.words.size() && j < b.words.size()) {
    if (a.words[i] == b.words[j]) {
      s += std::min(a.values[i], b.values[j]);
      ++i;
      ++j;
    } else if (a.words[i] < b.words[j]) {
      ++i;
    } else {
      ++j;
    }
  }
  return s;  // == 1 - 0.5 |a - b|_1 for L1-normalised non-negative vectors
}

void VocabularyOptions::Check() const {
  require(branching >= 2 && branching <= 256, "vocabulary branching must be in [2, 256]");
  require(depth >= 1 && depth <= 8, "vocabulary depth must be in [1, 8]");
  require(std::pow(static_cast<double>(branching), depth) <= 1e7,
          "vocabulary branching^depth must be <= 1e7 words");
  require(kmeans_iterations >= 1, "k-means iterations must be >= 1");
  require(max_descriptors >= 1, "max_descriptors must be >= 1");
}

VocabularyTree VocabularyTree::train(const std::vector<cv::Mat>& image_descriptors,
                                     DescriptorType type, const VocabularyOptions& options) {
  options.Check();
  int cols = -1, cv_type = -1;
  int64_t total = 0;
  for (const auto& d : image_descriptors) {
    if (d.empty()) continue;
    if (cols < 0) {
      cols = d.cols;
      cv_type = d.type();
    }
    if (d.cols != cols || d.type() != cv_type)
      throw InputError("vocabulary training: descriptors of different widths or types");
    total += d.rows;
  }
  if (total == 0) throw InputError("vocabulary training: no descriptors");
  const int expected_type = type == DescriptorType::kFloat ? CV_32F : CV_8U;
  if (cv_type != expected_type)
    throw InputError(
        "vocabulary training: descriptor type does not match (float needs CV_32F, "
        "binary CV_8U)");

  SplitMix64 rng(options.seed);
  // Gather (subsampled, seeded) training rows.
  std::vector<std::pair<int, int>> refs;  // (image, row)
  refs.reserve(static_cast<size_t>(total));
  for (size_t i = 0; i < image_descriptors.size(); ++i)
    for (int r = 0; r < image_descriptors[i].rows; ++r) refs.emplace_back(static_cast<int>(i), r);
  if (refs.size() > static_cast<size_t>(options.max_descriptors)) {
    for (size_t i = 0; i < static_cast<size_t>(options.max_descriptors); ++i) {
      const size_t j = i + rng.uniformIndex(refs.size() - i);
      std::swap(refs[i], refs[j]);
    }
    refs.resize(options.max_descriptors);
    std::sort(refs.begin(), refs.end());
  }
  cv::Mat data(static_cast<int>(refs.size()), cols, cv_type);
  for (size_t i = 0; i < refs.size(); ++i)
    image_descriptors[refs[i].first].row(refs[i].second).copyTo(data.row(static_cast<int>(i)));

  VocabularyTree tree;
  tree.branching_ = options.branching;
  tree.depth_ = options.depth;
  tree.type_ = type;
  tree.descriptor_bytes_ = rowBytes(data);
  std::vector<cv::Mat> centroid_rows;
  tree.nodes_.push_back(Node{});
  centroid_rows.push_back(cv::Mat::zeros(1, cols, cv_type));

  struct Pending {
    int node;
    int level;
    std::vector<int> idx;
  };
  std::deque<Pending> queue;
  std::vector<int> all(data.rows);
  std::iota(all.begin(), all.end(), 0);
  queue.push_back({0, 0, std::move(all)});
  while (!queue.empty()) {
    Pending p = std::move(queue.front());
    queue.pop_front();
    if (p.level >= options.depth || p.idx.size() <= static_cast<size_t>(options.branching))
      continue;  // a leaf
    cv::Mat centers;
    const auto assign =
        kmeans(data, p.idx, options.branching, options.kmeans_iterations, type, rng, centers);
    std::vector<std::vector<int>> groups(options.branching);
    for (size_t i = 0; i < p.idx.size(); ++i) groups[assign[i]].push_back(p.idx[i]);
    for (int c = 0; c < options.branching; ++c) {
      if (groups[c].empty()) continue;
      const int id = static_cast<int>(tree.nodes_.size());
      Node child;
      child.parent = p.node;
      tree.nodes_.push_back(child);
      tree.nodes_[p.node].children.push_back(id);
      centroid_rows.push_back(centers.row(c).clone());
      queue.push_back({id, p.level + 1, std::move(groups[c])});
    }
  }
  cv::vconcat(centroid_rows, tree.centroids_);
  int words = 0;
  for (auto& n : tree.nodes_)
    if (n.children.empty()) n.word = words++;
  // idf over the training images.
  std::vector<int> images_with(words, 0);
  int n_images = 0;
  for (const auto& d : image_descriptors) {
    if (d.empty()) continue;
    ++n_images;
    std::vector<int> w(d.rows);
    for (int r = 0; r < d.rows; ++r) w[r] = tree.wordOf(d, r);
    std::sort(w.begin(), w.end());
    w.erase(std::unique(w.begin(), w.end()), w.end());
    for (int x : w) ++images_with[x];
  }
  tree.idf_.resize(words);
  for (int w = 0; w < words; ++w)
    tree.idf_[w] =
        static_cast<float>(std::log(static_cast<double>(n_images) / std::max(1, images_with[w])));
  tree.setTrainingInfo(options.seed, n_images, static_cast<int64_t>(data.rows));
  return tree;
}

VocabularyTree VocabularyTree::fromParts(int branching, int depth, DescriptorType type,
                                         int descriptor_bytes, std::vector<int> parents,
                                         cv::Mat centroids, std::vector<int> words,
                                         std::vector<float> idf, const std::string& source) {
  auto fail = [&](const std::string& what) { throw InputError(source + ": vocabulary: " + what); };
  if (branching < 2 || branching > 256) fail("branching out of range");
  if (depth < 1 || depth > 8) fail("depth out of range");
  if (type == DescriptorType::kFloat ? (descriptor_bytes <= 0 || descriptor_bytes % 4 != 0)
                                     : descriptor_bytes <= 0)
    fail("bad descriptor width");
  if (descriptor_bytes > 4096) fail("descriptor width too large");
  const size_t n = parents.size();
  if (n == 0) fail("no nodes");
  if (words.size() != n) fail("word array size differs from node count");
  if (static_cast<size_t>(centroids.rows) != n || rowBytes(centroids) != descriptor_bytes)
    fail("centroid array size does not match");
  VocabularyTree t;
  t.branching_ = branching;
  t.depth_ = depth;
  t.type_ = type;
  t.descriptor_bytes_ = descriptor_bytes;
  t.nodes_.resize(n);
  std::vector<int> level(n, 0);
  if (parents[0] != -1) fail("node 0 must be the root");
  for (size_t i = 1; i < n; ++i) {
    const int p = parents[i];
    if (p < 0 || static_cast<size_t>(p) >= i) fail("node " + std::to_string(i) + ": bad parent");
    t.nodes_[i].parent = p;
    t.nodes_[p].children.push_back(static_cast<int>(i));
    level[i] = level[p] + 1;
    if (level[i] > depth) fail("node " + std::to_string(i) + " deeper than the depth");
    if (t.nodes_[p].children.size() > static_cast<size_t>(branching))
      fail("node " + std::to_string(p) + " has more children than the branching");
  }
  int next_word = 0;
  for (size_t i = 0; i < n; ++i) {
    const bool leaf = t.nodes_[i].children.empty();
    if (leaf ? words[i] != next_word : words[i] != -1)
      fail("node " + std::to_string(i) + ": bad word id");
    if (leaf) ++next_word;
    t.nodes_[i].word = words[i];
  }
  if (idf.size() != static_cast<size_t>(next_word)) fail("idf array size differs from word count");
  for (float v : idf)
    if (!std::isfinite(v) || v < 0) fail("idf weight not finite and >= 0");
  if (type == DescriptorType::kFloat) {
    for (int r = 0; r < centroids.rows; ++r)
      for (int c = 0; c < centroids.cols; ++c)
        if (!std::isfinite(centroids.at<float>(r, c))) fail("centroid not finite");
  }
  t.centroids_ = std::move(centroids);
  t.idf_ = std::move(idf);
  return t;
}

void VocabularyTree::checkDescriptors(const cv::Mat& d) const {
  const int expected = type_ == DescriptorType::kFloat ? CV_32F : CV_8U;
  if (d.type() != expected || rowBytes(d) != descriptor_bytes_)
    throw InputError("descriptors (" + std::to_string(rowBytes(d)) +
                     " bytes per row) do not match the vocabulary (" +
                     std::to_string(descriptor_bytes_) + " bytes, " +
                     (type_ == DescriptorType::kFloat ? "float" : "binary") + ")");
}

int VocabularyTree::wordOf(const cv::Mat& descriptors, int row) const {
  const uint8_t* q = descriptors.ptr(row);
  int node = 0;
  while (!nodes_[node].children.empty()) {
    int best = -1;
    double best_d = std::numeric_limits<double>::infinity();
    for (int c : nodes_[node].children) {
      const double d = rowDistance(q, centroids_.ptr(c), descriptor_bytes_, type_);
      if (d < best_d) {
        best_d = d;
        best = c;
      }
    }
    if (best < 0) best = nodes_[node].children.front();  // NaN input
    node = best;
  }
  return nodes_[node].word;
}

BowVector VocabularyTree::weighWords(const std::vector<uint32_t>& words,
                                     const std::vector<double>& tf) const {
  BowVector v;
  v.words = words;
  std::vector<double> vals(tf.size());
  for (size_t i = 0; i < tf.size(); ++i) vals[i] = tf[i] * idf_[v.words[i]];
  double sum = std::accumulate(vals.begin(), vals.end(), 0.0);
  if (sum <= 0) {  // every idf zero (one training image): fall back to tf
    vals = tf;
    sum = 1.0;
  }
  // Drop words of zero weight (present in every training image), then normalise.
  BowVector out;
  for (size_t i = 0; i < v.words.size(); ++i) {
    if (vals[i] <= 0) continue;
    out.words.push_back(v.words[i]);
    out.values.push_back(static_cast<float>(vals[i] / sum));
  }
  return out;
}

BowVector VocabularyTree::transform(const cv::Mat& descriptors) const {
  BowVector v;
  if (descriptors.empty() || nodes_.empty()) return v;
  checkDescriptors(descriptors);
  std::vector<uint32_t> w(descriptors.rows);
  for (int r = 0; r < descriptors.rows; ++r) w[r] = static_cast<uint32_t>(wordOf(descriptors, r));
  std::sort(w.begin(), w.end());
  const double inv_n = 1.0 / descriptors.rows;
  std::vector<double> tf;
  for (size_t i = 0; i < w.size();) {
    size_t j = i;
    while (j < w.size() && w[j] == w[i]) ++j;
    v.words.push_back(w[i]);
    tf.push_back(static_cast<double>(j - i) * inv_n);
    i = j;
  }
  return weighWords(v.words, tf);
}

BowVector VocabularyTree::transform(const cv::Mat& descriptors,
                                    const std::vector<float>& weights) const {
  BowVector v;
  if (descriptors.empty() || nodes_.empty()) return v;
  checkDescriptors(descriptors);
  require(weights.size() == static_cast<size_t>(descriptors.rows),
          "vocabulary: one weight per descriptor row");
  std::vector<std::pair<uint32_t, float>> w(descriptors.rows);
  double total = 0;
  for (int r = 0; r < descriptors.rows; ++r) {
    require(weights[r] >= 0 && std::isfinite(weights[r]), "vocabulary: weights must be >= 0");
    w[r] = {static_cast<uint32_t>(wordOf(descriptors, r)), weights[r]};
    total += weights[r];
  }
  if (total <= 0) return v;
  std::sort(w.begin(), w.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  std::vector<double> tf;
  for (size_t i = 0; i < w.size();) {
    size_t j = i;
    double sum_w = 0;
    for (; j < w.size() && w[j].first == w[i].first; ++j) sum_w += w[j].second;
    v.words.push_back(w[i].first);
    tf.push_back(sum_w / total);
    i = j;
  }
  return weighWords(v.words, tf);
}

bool VocabularyTree::operator==(const VocabularyTree& o) const {
  if (branching_ != o.branching_ || depth_ != o.depth_ || type_ != o.type_ ||
      descriptor_bytes_ != o.descriptor_bytes_ || nodes_.size() != o.nodes_.size() ||
      idf_ != o.idf_ || seed_ != o.seed_ || training_images_ != o.training_images_ ||
      training_descriptors_ != o.training_descriptors_)
    return false;
  for (size_t i = 0; i < nodes_.size(); ++i)
    if (nodes_[i].parent != o.nodes_[i].parent || nodes_[i].word != o.nodes_[i].word ||
        nodes_[i].children != o.nodes_[i].children)
      return false;
  if (centroids_.size() != o.centroids_.size() || centroids_.type() != o.centroids_.type())
    return false;
  for (int r = 0; r < centroids_.rows; ++r)
    if (std::memcmp(centroids_.ptr(r), o.centroids_.ptr(r), descriptor_bytes_) != 0) return false;
  return true;
}

void RetrievalDatabase::reset(int num_words) {
  index_.assign(std::max(0, num_words), {});
  vectors_.clear();
}

int RetrievalDatabase::add(BowVector v) {
  const uint32_t id = static_cast<uint32_t>(vectors_.size());
  if (v.words.size() != v.values.size()) throw InputError("BoW vector: word/value sizes differ");
  for (size_t i = 0; i < v.words.size(); ++i) {
    if (v.words[i] >= index_.size())
      throw InputError("BoW vector of frame " + std::to_string(id) + ": word " +
                       std::to_string(v.words[i]) + " out of range");
    if (i > 0 && v.words[i] <= v.words[i - 1])
      throw InputError("BoW vector of frame " + std::to_string(id) + ": words not increasing");
    if (!std::isfinite(v.values[i]) || v.values[i] < 0 || v.values[i] > 1.0001f)
      throw InputError("BoW vector of frame " + std::to_string(id) + ": weight out of range");
    index_[v.words[i]].push_back({id, v.values[i]});
  }
  vectors_.push_back(std::move(v));
  return static_cast<int>(id);
}

namespace {
std::vector<RetrievalResult> topK(std::vector<RetrievalResult> r, int k) {
  auto better = [](const RetrievalResult& a, const RetrievalResult& b) {
    return a.score != b.score ? a.score > b.score : a.frame < b.frame;
  };
  const size_t kk = std::min(r.size(), static_cast<size_t>(std::max(0, k)));
  std::partial_sort(r.begin(), r.begin() + kk, r.end(), better);
  r.resize(kk);
  return r;
}
}  // namespace

std::vector<RetrievalResult> RetrievalDatabase::query(const BowVector& q, int k) const {
  std::vector<double> acc(vectors_.size(), 0.0);
  std::vector<uint32_t> touched;
  for (size_t i = 0; i < q.words.size(); ++i) {
    if (q.words[i] >= index_.size()) continue;
    const float qv = q.values[i];
    for (const Entry& e : index_[q.words[i]]) {
      if (acc[e.frame] == 0.0) touched.push_back(e.frame);
      acc[e.frame] += std::min(qv, e.value);
    }
  }
  std::vector<RetrievalResult> r;
  r.reserve(touched.size());
  for (uint32_t f : touched) r.push_back({static_cast<int>(f), acc[f]});
  return topK(std::move(r), k);
}

std::vector<RetrievalResult> RetrievalDatabase::queryLinear(const BowVector& q, int k) const {
  std::vector<RetrievalResult> r;
  for (size_t f = 0; f < vectors_.size(); ++f) {
    const double s = l1Score(q, vectors_[f]);
    if (s > 0) r.push_back({static_cast<int>(f), s});
  }
  return topK(std::move(r), k);
}

}  // namespace semloc
