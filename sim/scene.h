#pragma once
// What may change in a room between mapping it and localizing in it: people walking through
// it, lamps switched off, the light dimmer or from elsewhere, furniture moved, posters replaced.
// A world's `scenes:` declare variants (sim/worlds/README.md); scene_variants.h applies them.

#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

#include "common/pose2.h"

namespace tether::sim {

// A person walking a path there and back: a textured vertical cylinder seen by the cameras.
struct Person {
  std::vector<Eigen::Vector2d> path;  // at least two points
  double speed = 1.0;                 // m/s
  double start_s = 0.0;               // s: where on the walk the person is at time 0
  double radius = 0.2;                // m
  double height = 1.75;               // m
  std::string texture;                // clothes (a texture file; empty: plain)
  double texture_scale = 0.6;         // m: height of one copy of the texture
  // Position and walking direction at time t (s).
  common::Pose2 poseAt(double t) const;
};

// A ceiling lamp switched off: its panel dark, and the light around it dimmed by `depth` at
// `at`, falling smoothly to nothing at `radius`.
struct LampOff {
  Eigen::Vector2d at = Eigen::Vector2d::Zero();
  double radius = 2.0;  // m
  double depth = 0.4;   // fraction of the light lost under the lamp
};

struct BoxMove {
  int box = 0;                                   // index into World::boxes
  Eigen::Vector2d by = Eigen::Vector2d::Zero();  // m
};

struct PosterSwap {
  int wall = 0, poster = 0;  // indices into World::walls and its posters
  std::string texture;
};

struct SceneVariant {
  std::string name;
  std::optional<double> light_intensity;
  std::optional<double> light_azimuth;  // rad
  std::vector<LampOff> lamps_off;
  std::vector<Person> people;
  std::vector<BoxMove> box_moves;
  std::vector<PosterSwap> poster_swaps;
};

}  // namespace tether::sim
