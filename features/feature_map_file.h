#pragma once
// The feature map file (format "tether-feature-map", version 1; layout in features/README.md):
// a text magic line, the version, a byte-order mark, the payload size, a little-endian binary
// payload and its CRC-32. The loader checks everything it reads and names the file, the field,
// the value and the byte offset.

#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "features/feature_map.h"

namespace tether::features {

class FeatureMapFileError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

constexpr const char* kFeatureMapFormatName = "tether-feature-map";
constexpr uint32_t kFeatureMapFormatVersion = 1;

// Throws FeatureMapFileError when the map holds what the loader would reject.
std::vector<uint8_t> serializeFeatureMap(const FeatureMap& map);
FeatureMap parseFeatureMap(const std::vector<uint8_t>& bytes, const std::string& name);

void saveFeatureMap(const FeatureMap& map, const std::string& file);  // temporary + rename
FeatureMap loadFeatureMap(const std::string& file);

}  // namespace tether::features
