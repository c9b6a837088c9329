#pragma once

#include <cstdint>
#include <opencv2/core.hpp>
#include <string>
#include <utility>
#include <vector>

namespace semloc {

// A sparse bag-of-words vector: (word id, weight) sorted by word id, L1-normalised.
struct BowVector {
  std::vector<uint32_t> words;
  std::vector<float> values;
  size_t size() const { return words.size(); }
  bool empty() const { return words.empty(); }
  bool operator==(const BowVector&) const = default;
};

// DBoW2's L1 score of two L1-normalised vectors: 1 - 0.5 * |a - b|_1, in [0, 1].
double l1Score(const BowVector& a, const BowVector& b);

enum class DescriptorType { kFloat = 0, kBinary = 1 };

struct VocabularyOptions {
  int branching = 10;  // k of the hierarchical k-means
  int depth = 4;       // levels below the root (up to branching^depth words)
  int kmeans_iterations = 10;
  int max_descriptors = 200000;  // training descriptors are subsampled (seeded) beyond this
  uint64_t seed = 0;

  void Check() const;  // throws OptionError
};

// A vocabulary tree (Nister & Stewenius; weighting and scoring as DBoW2): hierarchical k-means
// (k-means++ seeding; binary centroids by bitwise majority), tf-idf weights, L1 scoring.
// Immutable after training or loading: const methods are safe from many threads.
class VocabularyTree {
 public:
  struct Node {
    int parent = -1;
    int word = -1;              // word id for leaves, -1 otherwise
    std::vector<int> children;  // empty for leaves
  };

  VocabularyTree() = default;

  // Trains on the descriptors of a set of images (one cv::Mat per image, CV_32F rows for
  // float descriptors, CV_8U rows for binary ones; all the same width). The idf weights are
  // log(N / n_w) over these images. Throws InputError when there are no descriptors.
  static VocabularyTree train(const std::vector<cv::Mat>& image_descriptors, DescriptorType type,
                              const VocabularyOptions& options);

  // Builds a tree from its parts (as stored); throws InputError naming `source` when the parts
  // are inconsistent (parents not before children, word ids not 0..W-1, sizes).
  static VocabularyTree fromParts(int branching, int depth, DescriptorType type,
                                  int descriptor_bytes, std::vector<int> parents, cv::Mat centroids,
                                  std::vector<int> words, std::vector<float> idf,
                                  const std::string& source);

  bool empty() const { return nodes_.empty(); }
  int numWords() const { return static_cast<int>(idf_.size()); }
  int numNodes() const { return static_cast<int>(nodes_.size()); }
  int branching() const { return branching_; }
  int depth() const { return depth_; }
  DescriptorType type() const { return type_; }
  int descriptorBytes() const { return descriptor_bytes_; }
  const std::vector<Node>& nodes() const { return nodes_; }
  const cv::Mat& centroids() const { return centroids_; }  // one row per node (row 0 = root)
  const std::vector<float>& idf() const { return idf_; }
  uint64_t seed() const { return seed_; }
  int trainingImages() const { return training_images_; }
  int64_t trainingDescriptors() const { return training_descriptors_; }

  // Word of one descriptor row (greedy descent).
  int wordOf(const cv::Mat& descriptors, int row) const;
  // The tf-idf vector of an image's descriptors, L1-normalised. Throws InputError when the
  // descriptor type or width does not match the vocabulary.
  BowVector transform(const cv::Mat& descriptors) const;
  // The same with a weight (>= 0) per descriptor row: a word's term frequency is the share of
  // the weight of the rows it holds (equal weights: transform(descriptors), up to rounding).
  BowVector transform(const cv::Mat& descriptors, const std::vector<float>& weights) const;

  bool operator==(const VocabularyTree& other) const;

  // Provenance kept with a stored tree.
  void setTrainingInfo(uint64_t seed, int images, int64_t descriptors) {
    seed_ = seed;
    training_images_ = images;
    training_descriptors_ = descriptors;
  }

 private:
  void checkDescriptors(const cv::Mat& descriptors) const;
  // tf-idf weights of sorted distinct words from their term frequencies, L1-normalised.
  BowVector weighWords(const std::vector<uint32_t>& words, const std::vector<double>& tf) const;

  int branching_ = 10, depth_ = 4;
  DescriptorType type_ = DescriptorType::kFloat;
  int descriptor_bytes_ = 0;
  std::vector<Node> nodes_;
  cv::Mat centroids_;
  std::vector<float> idf_;
  uint64_t seed_ = 0;
  int training_images_ = 0;
  int64_t training_descriptors_ = 0;
};

struct RetrievalResult {
  int frame = -1;
  double score = 0;
};

// An inverted-index database of BoW vectors, one per frame (frame ids 0..N-1 in add order).
// Read-only use (query) is safe from many threads.
class RetrievalDatabase {
 public:
  RetrievalDatabase() = default;
  explicit RetrievalDatabase(int num_words) { reset(num_words); }

  void reset(int num_words);
  int add(BowVector v);  // returns the frame id; throws InputError on a word out of range
  size_t size() const { return vectors_.size(); }
  int numWords() const { return static_cast<int>(index_.size()); }
  const std::vector<BowVector>& vectors() const { return vectors_; }

  // Top-k frames by L1 score through the inverted index, best first; ties by frame id.
  // Frames sharing no word with the query are not returned.
  std::vector<RetrievalResult> query(const BowVector& q, int k) const;
  // The same by scoring every frame (the reference the benchmark compares against).
  std::vector<RetrievalResult> queryLinear(const BowVector& q, int k) const;

 private:
  struct Entry {
    uint32_t frame;
    float value;
  };
  std::vector<std::vector<Entry>> index_;
  std::vector<BowVector> vectors_;
};

}  // namespace semloc
