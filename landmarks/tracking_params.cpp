#include "landmarks/tracking_params.h"

#include <stdexcept>
#include <string>

namespace tether::landmarks {

void TrackingParams::validate() const {
  auto bad = [](const char* field, double v, const char* want) {
    throw std::invalid_argument(std::string("tracking parameter ") + field + " = " +
                                std::to_string(v) + ": expected " + want);
  };
  if (patch_half < 2 || patch_half > 40) bad("patch_half", patch_half, "2..40");
  if (search_radius < 1 || search_radius > 100) bad("search_radius", search_radius, "1..100");
  if (wide_search_radius < search_radius || wide_search_radius > 200)
    bad("wide_search_radius", wide_search_radius, "search_radius..200");
  if (!(min_correlation > -1.0 && min_correlation < 1.0))
    bad("min_correlation", min_correlation, "-1 < value < 1");
  if (neighbours < 1) bad("neighbours", neighbours, ">= 1");
  if (!(neighbour_radius >= 1.0)) bad("neighbour_radius", neighbour_radius, ">= 1");
  if (max_prototypes < 1) bad("max_prototypes", max_prototypes, ">= 1");
}

}  // namespace tether::landmarks
