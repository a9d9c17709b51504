#pragma once
// The map file (format "tether-landmark-map", version 2; layout in docs/MAP_FORMAT.md): a text
// magic line, the version, the payload size, a little-endian binary payload and its CRC-32.
// Version 2 adds the camera calibration the map was learned with; version 1 files (without it)
// still load. The loader checks everything it reads — truncation, version, sizes that disagree,
// NaN or out-of-range values, trailing bytes, the checksum — and names the field and where it is.

#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "landmarks/landmark_map.h"

namespace tether::landmarks {

class MapFileError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

constexpr const char* kMapFormatName = "tether-landmark-map";
constexpr uint32_t kMapFormatVersion = 2;  // written; 1 and 2 are read

// Serializes; throws MapFileError if the map holds values the loader would reject (NaN, sizes
// that disagree), so an invalid map is never written.
std::vector<uint8_t> serializeMap(const LandmarkMap& map);
// Parses and validates; `name` is used in error messages (the file name).
LandmarkMap parseMap(const std::vector<uint8_t>& bytes, const std::string& name);

void saveMap(const LandmarkMap& map, const std::string& file);
LandmarkMap loadMap(const std::string& file);

// CRC-32 (IEEE 802.3, the zlib one) of a byte range.
uint32_t crc32(const uint8_t* data, size_t size);

}  // namespace tether::landmarks
