#pragma once

#include <cstdint>

#include "semloc/report/html_report.h"

namespace semloc::test {

// A report from made-up data (seeded): two CDFs, a trajectory figure, the success-rate bars, one
// table and one PNG match figure. Small unless `full` (all figures and modes).
HtmlReport sampleReport(uint64_t seed = 7, bool full = false);

}  // namespace semloc::test
