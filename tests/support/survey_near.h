#pragma once

// Survey frames near the frames of a query sequence: small, fast test maps that cover the queries.
#include <vector>

#include "semloc/geometry/pose.h"
#include "semloc/io/dataset.h"
#include "semloc/map/map_builder.h"

namespace semloc::test {

// The survey images whose pose is near (viewsNear) the ground truth of any query frame, in survey
// order. Query frames without ground truth are ignored.
inline std::vector<SequenceImage> surveyImagesNear(const std::vector<SequenceImage>& survey,
                                                   const SequenceData& query, double max_m,
                                                   double max_axis_deg) {
  std::vector<SequenceImage> kept;
  for (const auto& im : survey)
    for (const auto& q : query.frames)
      if (q.T_world_cam && viewsNear(*q.T_world_cam, im.T_world_cam, max_m, max_axis_deg)) {
        kept.push_back(im);
        break;
      }
  return kept;
}

}  // namespace semloc::test
