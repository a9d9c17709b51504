#pragma once
// Checks, before a single-robot session starts anything, that its map can serve the world: the
// file exists and loads (landmarks/map_file.h validates it), and it was learned with the camera
// the world's explorer carries (size and focal length), since the localizer compares the
// explorer's images with the map's landmark models pixel for pixel.

#include <string>

#include "landmarks/landmark_map.h"
#include "sim/world.h"

namespace tether::session {

// Returns the loaded map. Throws std::runtime_error naming the file and what is wrong.
landmarks::LandmarkMap loadMapForWorld(const std::string& map_file, const sim::World& world);

}  // namespace tether::session
