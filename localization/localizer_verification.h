#pragma once
// Guided verification, the pose search's third stage (localizer_search.h): every landmark
// predicted in view at a pose (moved by the view's most probable tilt and roll) is searched for
// around its prediction with its nearest template (the paper's "predictive model and
// tracking"); the pose is refined with what was found and the search repeated from there. The
// evidence for the pose is the guided matches' likelihood ratio, each against its search
// window, plus the detection evidence of what was found and missed (localizer_params.h).

#include <vector>

#include "localization/localizer_search.h"

namespace tether::localization {

// `opt` verified in at least `rounds` rounds of search and refinement; a full verification
// (rounds >= guided_rounds) goes on while a refinement still moves the pose, up to
// guided_max_rounds. Without guided matching: the bottom-up posterior's summary at opt.
VerifiedPose verifyPose(const SearchContext& ctx, const Optimum& opt, int rounds);

// The best distinct optima (up to verify_hypotheses with guided matching, else one), each
// fully verified and offered to `state`.
void verifyOptima(const SearchContext& ctx, const std::vector<Optimum>& optima, SearchState* state);

}  // namespace tether::localization
