#pragma once
// Refiners, the pose search's fourth stage (localizer_search.h): each proposes more poses from
// the best verified one so far and verifies them like the optima (localizer_verification.h);
// a better one becomes the estimate, and most are also rivals for the ambiguity test. They run
// in order from defaultRefiners(), each seeing what the ones before it found.

#include <memory>
#include <vector>

#include "localization/localizer_search.h"

namespace tether::localization {

class Refiner {
 public:
  virtual ~Refiner() = default;
  virtual const char* name() const = 0;
  virtual void refine(const SearchContext& ctx, SearchState* state) const = 0;
};

// Where the robot believes it is (LocalizeOptions::start, when ctx.from_start): when the
// bottom-up matches miss the place (a periodic texture, a view whose candidates match little)
// the guided search from near it still finds the landmarks in view.
class StartRefiner : public Refiner {
 public:
  const char* name() const override { return "start"; }
  void refine(const SearchContext& ctx, SearchState* state) const override;
};

// Aliasing: a periodic texture (or rows of alike corners) explains a pose turned by its period
// almost as well as the true one. When the best pose leaves more than 1 - alias_found_fraction
// of the expected landmarks unfound, the headings alias_steps grid steps around it are
// verified in one round each, and the best of them fully.
class AliasHeadingRefiner : public Refiner {
 public:
  const char* name() const override { return "alias headings"; }
  void refine(const SearchContext& ctx, SearchState* state) const override;
};

// Twins (landmark_twins.h): where the found landmarks' look-alikes were seen, the same view fits
// as well. The twins' models, given the image points of the landmarks they stand for, place
// that pose; it is verified (a rival for the ambiguity test, or the better estimate).
class TwinRefiner : public Refiner {
 public:
  const char* name() const override { return "twins"; }
  void refine(const SearchContext& ctx, SearchState* state) const override;
};

// The ridge: a view of far surfaces hardly tells a sideways step from a turn, and along that
// line the guided refinement stops at local optima. When the estimate is turned from the
// heading searched around by more than ridge_min_turn_deg, poses along the line where it trades
// position for heading, on the side that turns it back, are verified too. They are not rivals
// for the ambiguity test: a ridge pose near a right estimate may score within its margin.
class RidgeRefiner : public Refiner {
 public:
  const char* name() const override { return "ridge"; }
  void refine(const SearchContext& ctx, SearchState* state) const override;
};

// Start, alias headings, twins, ridge: the order the localizer runs them in.
std::vector<std::unique_ptr<Refiner>> defaultRefiners();

}  // namespace tether::localization
