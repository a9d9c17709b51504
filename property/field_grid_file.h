#pragma once
// A FieldGrid on disk: DIR/NAME.yaml, a header in the spirit of the map-server format, beside
// two 16-bit PGM images, NAME_mean.pgm and NAME_sd.pgm (top row = largest y):
//   format: tether_field_grid 1
//   property: radiation_uSv_h
//   units: uSv/h
//   resolution: 0.05            # m per pixel
//   origin: [x, y, 0]           # m: the lower-left pixel's corner
//   mean: {image: NAME_mean.pgm, offset: 0.1, scale: 2.5e-05}   # value = offset + scale * pixel
//   sd: {image: NAME_sd.pgm, offset: 0, scale: 1e-06}
// The 16 bits resolve the value range in 65535 steps.

#include <string>

#include "property/field_grid.h"

namespace tether::property {

// Returns the YAML's path; throws std::runtime_error if it cannot write.
std::string saveFieldGrid(const FieldGrid& grid, const std::string& dir, const std::string& name);
// Throws std::runtime_error naming the file, the key and the value on any problem.
FieldGrid loadFieldGrid(const std::string& yaml_path);

}  // namespace tether::property
