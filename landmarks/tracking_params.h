#pragma once
// How a landmark's templates are matched in an image: the learner tracks with these parameters
// and the map records them, so that the localizer matches the same way.

namespace tether::landmarks {

struct TrackingParams {
  int patch_half = 8;             // templates are (2h+1) x (2h+1) px
  int search_radius = 10;         // px either side of the prediction (a ~20x20 window)
  int wide_search_radius = 30;    // px, while fewer than 3 non-collinear matches predict
  double min_correlation = 0.8;   // normalized correlation needed to accept a match
  int neighbours = 8;             // growth: the k nearest training poses ...
  double neighbour_radius = 2.5;  // ... closer than this many median nearest-neighbour
                                  // spacings; prediction uses all matches in that radius
  int max_prototypes = 60;        // bootstrap candidates tracked, strongest first

  void validate() const;  // throws std::invalid_argument naming the field and value
};

}  // namespace tether::landmarks
