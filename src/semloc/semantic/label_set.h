#pragma once

#include <cstdint>
#include <iosfwd>
#include <vector>

namespace semloc {

// A set of class ids (a keypoint's labels, a class filter): a bit set without a size limit. Ids
// 0..63 live in one inline word, so the common case (the ISS set's 8 classes) costs no
// allocation and the class tests are one AND; larger ids (COCO's 80, more) add words on the heap.
// The set is kept normalised (no trailing zero word), so equality is plain member equality.
class LabelSet {
 public:
  constexpr LabelSet() = default;
  // The set whose bits 0..63 are `low` (implicit: keeps the 64-bit mask literals of call sites).
  constexpr LabelSet(uint64_t low) : low_(low) {}  // NOLINT(google-explicit-constructor)

  // {id}; id >= 0.
  static LabelSet of(int id);
  // Bit i of word w is class id 64 w + i; words[0] is the inline word.
  static LabelSet fromWords(const std::vector<uint64_t>& words);

  void set(int id);
  bool has(int id) const {
    if (id < 64) return id >= 0 && ((low_ >> id) & 1u);
    const size_t w = static_cast<size_t>(id / 64) - 1;
    return w < high_.size() && ((high_[w] >> (id % 64)) & 1u);
  }
  bool any() const { return low_ != 0 || !high_.empty(); }
  bool empty() const { return !any(); }
  explicit operator bool() const { return any(); }
  bool intersects(const LabelSet& o) const {
    return (low_ & o.low_) != 0 || (!high_.empty() && !o.high_.empty() && intersectsHigh(o));
  }
  // This set without the ids of `o` (a & ~b).
  LabelSet minus(const LabelSet& o) const;
  int count() const;
  // The largest id, -1 when empty.
  int maxId() const;
  // The ids in ascending order.
  std::vector<int> ids() const;
  template <class F>
  void forEach(F&& f) const {
    for (size_t w = 0; w <= high_.size(); ++w)
      for (uint64_t bits = word(w); bits != 0; bits &= bits - 1)
        f(static_cast<int>(64 * w) + __builtin_ctzll(bits));
  }

  // Words: 1 + the heap words; word(w) is 0 beyond them.
  size_t words() const { return 1 + high_.size(); }
  uint64_t word(size_t w) const { return w == 0 ? low_ : w <= high_.size() ? high_[w - 1] : 0; }
  uint64_t low() const { return low_; }

  LabelSet& operator|=(const LabelSet& o);
  LabelSet& operator&=(const LabelSet& o);
  friend LabelSet operator|(LabelSet a, const LabelSet& b) { return a |= b; }
  friend LabelSet operator&(LabelSet a, const LabelSet& b) { return a &= b; }
  friend bool operator==(const LabelSet& a, const LabelSet& b) = default;

 private:
  bool intersectsHigh(const LabelSet& o) const;
  void trim();

  uint64_t low_ = 0;
  std::vector<uint64_t> high_;  // ids 64.. (word w holds ids 64 (w + 1) ..); no trailing 0
};

// "{0, 3, 70}" (test output, messages).
std::ostream& operator<<(std::ostream& o, const LabelSet& s);

}  // namespace semloc
