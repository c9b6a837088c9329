#include "semloc/map/tracks.h"

#include <cstdint>
#include <map>
#include <numeric>
#include <utility>

namespace semloc {

namespace {

// Disjoint sets of keypoints; every set's root is its smallest member.
struct UnionFind {
  std::vector<uint32_t> parent;
  explicit UnionFind(size_t n) : parent(n) { std::iota(parent.begin(), parent.end(), 0u); }
  uint32_t find(uint32_t x) {
    while (parent[x] != x) {
      parent[x] = parent[parent[x]];
      x = parent[x];
    }
    return x;
  }
  void unite(uint32_t a, uint32_t b) {
    a = find(a);
    b = find(b);
    if (a == b) return;
    if (a < b)
      parent[b] = a;
    else
      parent[a] = b;
  }
};

// Every keypoint's component, in order of the components' first keypoints.
std::vector<Track> components(const std::vector<size_t>& frame_sizes,
                              const std::vector<PairMatches>& matches) {
  const size_t nk = frame_sizes.size();
  std::vector<size_t> offset(nk + 1, 0);
  for (size_t k = 0; k < nk; ++k) offset[k + 1] = offset[k] + frame_sizes[k];
  UnionFind uf(offset[nk]);
  for (const auto& pm : matches)
    for (const auto& m : pm.verified)
      uf.unite(static_cast<uint32_t>(offset[pm.a] + m.queryIdx),
               static_cast<uint32_t>(offset[pm.b] + m.trainIdx));
  std::map<uint32_t, size_t> root_track;
  std::vector<Track> all;
  for (size_t k = 0; k < nk; ++k) {
    for (size_t i = 0; i < frame_sizes[k]; ++i) {
      const uint32_t id = static_cast<uint32_t>(offset[k] + i);
      const uint32_t r = uf.find(id);
      auto [it, inserted] = root_track.emplace(r, all.size());
      if (inserted) all.emplace_back();
      all[it->second].push_back({static_cast<int>(k), static_cast<int>(i)});
    }
  }
  return all;
}

}  // namespace

TrackSet buildTracks(const std::vector<size_t>& frame_sizes,
                     const std::vector<PairMatches>& matches, int min_track_length) {
  TrackSet out;
  for (auto& t : components(frame_sizes, matches)) {
    if (t.size() < 2) continue;  // unmatched keypoint
    ++out.all;
    bool dup = false;
    for (size_t i = 1; i < t.size(); ++i) dup |= t[i].frame == t[i - 1].frame;  // sorted by frame
    if (dup) {
      ++out.inconsistent;
      continue;
    }
    if (t.size() < static_cast<size_t>(min_track_length)) {
      ++out.too_short;
      continue;
    }
    out.tracks.push_back(std::move(t));
  }
  return out;
}

}  // namespace semloc
