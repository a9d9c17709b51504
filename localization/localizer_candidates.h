#pragma once
// Candidate generation, the pose search's first stage (localizer_search.h): every hypothesis'
// bottom-up posterior scored on the coarse grid of positions and sampled headings, with the
// landmarks' predictions tabulated per cell (localizer_group.h), and the best separated cells
// kept as starts for the optimiser.

#include <vector>

#include "localization/localizer_search.h"

namespace tether::localization {

// A grid cell and sampled heading of hypothesis h, with its approximate log posterior ratio.
struct GridStart {
  double score;
  int h, cx, cy, t;  // t: heading steps from the hypothesis' centre
};

// Up to params.optimiser.starts cells, best first, each more than two cells or heading steps from
// every better one, all within params.optimiser.start_gap of the best cell.
std::vector<GridStart> gridStarts(const SearchContext& ctx);

}  // namespace tether::localization
