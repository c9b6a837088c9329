#pragma once

#include <string>

#include "semloc/features/extractor.h"

namespace semloc {

// Keypoints and descriptors as CSV, with the columns of the SURF reference files
// (../shared/data/surf-reference/): x,y,size,angle,response,octave,laplacian,d0..d(N-1).
// laplacian = KeyPoint::class_id (the Laplacian sign for SURF). Float descriptors are written
// with 5 decimals, binary ones as one integer (0..255) per byte.
std::string featuresToCsv(const Features& features);

}  // namespace semloc
