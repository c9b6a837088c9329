#include "semloc/semantic/label_set.h"

#include <algorithm>
#include <ostream>

namespace semloc {

LabelSet LabelSet::of(int id) {
  LabelSet s;
  s.set(id);
  return s;
}

LabelSet LabelSet::fromWords(const std::vector<uint64_t>& words) {
  LabelSet s;
  if (words.empty()) return s;
  s.low_ = words[0];
  s.high_.assign(words.begin() + 1, words.end());
  s.trim();
  return s;
}

void LabelSet::set(int id) {
  if (id < 0) return;
  if (id < 64) {
    low_ |= uint64_t{1} << id;
    return;
  }
  const size_t w = static_cast<size_t>(id / 64) - 1;
  if (high_.size() <= w) high_.resize(w + 1, 0);
  high_[w] |= uint64_t{1} << (id % 64);
}

bool LabelSet::intersectsHigh(const LabelSet& o) const {
  const size_t n = std::min(high_.size(), o.high_.size());
  for (size_t w = 0; w < n; ++w)
    if ((high_[w] & o.high_[w]) != 0) return true;
  return false;
}

LabelSet LabelSet::minus(const LabelSet& o) const {
  LabelSet r = *this;
  r.low_ &= ~o.low_;
  for (size_t w = 0; w < r.high_.size() && w < o.high_.size(); ++w) r.high_[w] &= ~o.high_[w];
  r.trim();
  return r;
}

int LabelSet::count() const {
  int n = __builtin_popcountll(low_);
  for (const uint64_t w : high_) n += __builtin_popcountll(w);
  return n;
}

int LabelSet::maxId() const {
  if (!high_.empty())
    return static_cast<int>(64 * high_.size()) + 63 - __builtin_clzll(high_.back());
  return low_ == 0 ? -1 : 63 - __builtin_clzll(low_);
}

std::vector<int> LabelSet::ids() const {
  std::vector<int> out;
  forEach([&](int id) { out.push_back(id); });
  return out;
}

LabelSet& LabelSet::operator|=(const LabelSet& o) {
  low_ |= o.low_;
  if (high_.size() < o.high_.size()) high_.resize(o.high_.size(), 0);
  for (size_t w = 0; w < o.high_.size(); ++w) high_[w] |= o.high_[w];
  return *this;
}

LabelSet& LabelSet::operator&=(const LabelSet& o) {
  low_ &= o.low_;
  if (high_.size() > o.high_.size()) high_.resize(o.high_.size());
  for (size_t w = 0; w < high_.size(); ++w) high_[w] &= o.high_[w];
  trim();
  return *this;
}

void LabelSet::trim() {
  while (!high_.empty() && high_.back() == 0) high_.pop_back();
}

std::ostream& operator<<(std::ostream& o, const LabelSet& s) {
  o << '{';
  bool first = true;
  s.forEach([&](int id) {
    o << (first ? "" : ", ") << id;
    first = false;
  });
  return o << '}';
}

}  // namespace semloc
