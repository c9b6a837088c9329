#pragma once

#include <cstddef>
#include <vector>

#include "semloc/map/map_stages.h"

namespace semloc {

// Stage 6: tracks from the verified matches: the connected components of the match graph over
// all keypoints (frame_sizes[k] keypoints in frame k). A component of two or more keypoints is
// a track; it is dropped as inconsistent when it holds two keypoints of one frame, and as too
// short with fewer than min_track_length observations. Kept tracks are sorted by frame, in the
// order of their first keypoint (frame, then keypoint index).
TrackSet buildTracks(const std::vector<size_t>& frame_sizes,
                     const std::vector<PairMatches>& matches, int min_track_length);

}  // namespace semloc
