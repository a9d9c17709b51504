#pragma once
// The simulated world: walls (textured or plain), furniture-like boxes, odometry hazards,
// rooms with their base stations, doorways, robot start poses and the sensor and noise
// parameters, loaded from sim/worlds/NAME.yaml (format documented in sim/worlds/README.md).
// Coordinates: metres, world frame of DESIGN.md (x right, y up on the plan, θ CCW from +x).

#include <Eigen/Core>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "common/pose2.h"
#include "sim/camera_model.h"
#include "sim/diff_drive.h"
#include "sim/laser_params.h"
#include "sim/odometry_model.h"
#include "sim/scalar_field.h"
#include "sim/scene.h"
#include "sim/sensor_timing.h"
#include "sim/texture.h"

namespace tether::sim {

// A picture hung on a wall: `at` metres along the wall from a, `bottom` above the floor.
struct Poster {
  double at = 0.0, width = 0.6;       // m along the wall
  double bottom = 0.8, height = 0.6;  // m
  std::string texture;                // file name (stretched over the poster)
  double contrast = 1.0;              // scales the picture's intensities around 0.5
};

struct Wall {
  Eigen::Vector2d a, b;
  double height = 2.0;  // m
  std::string texture;  // file name; empty: plain wall of `intensity`
  double texture_scale =
      1.0;                 // m: height of one copy of the texture (it tiles from a and the floor)
  double intensity = 0.6;  // [0, 1]; plain walls, and the mean brightness of textured ones
  std::vector<Poster> posters;
};

// A furniture-like obstacle: a rectangle of `size` (along its x, y) rotated by `angle`.
struct Box {
  Eigen::Vector2d center;
  Eigen::Vector2d size;
  double angle = 0.0;  // rad
  double height = 0.8;
  std::string texture;  // faces; empty: plain
  double intensity = 0.5;
  double texture_scale = 0.5;  // m, as for walls
  // The four corners, counter-clockwise.
  std::vector<Eigen::Vector2d> corners() const;
};

// Something on the floor that disturbs odometry: crossing it jolts the true heading by
// heading_jolt (rad, signed, CCW positive) without the encoders noticing (paper Exp. 1 cable).
struct Hazard {
  Eigen::Vector2d a, b;
  double heading_jolt = 0.0;
};

struct Room {
  std::string name;
  std::vector<Eigen::Vector2d> polygon;  // free floor, counter-clockwise
  common::Pose2 base_station;            // where the base stands while this room is mapped
  bool contains(const Eigen::Vector2d& p) const;
};

struct Doorway {
  Eigen::Vector2d center;
  double width = 0.9;
};

// How the floor and ceiling look and the light falls.
struct Appearance {
  double ceiling_height = 2.5;  // m
  double floor_intensity = 0.42;
  double ceiling_intensity = 0.82;
  double floor_tile = 0.5;           // m, floor tile size (0: untiled)
  std::string floor_texture;         // optional photograph laid on the floor
  double floor_texture_scale = 1.0;  // m per texture copy
  double light_azimuth = 0.6;        // rad, direction the light comes from (wall shading)
  bool ceiling_lights = true;        // bright panels in the ceiling
  double light_intensity = 1.0;      // scales all reflected light (the lamps stay bright)
  std::vector<LampOff> lamps_off;    // ceiling panels switched off, darkening the room near them
};

// Body and noise parameters of one robot.
struct RobotSpec {
  double radius = 0.2;       // m, body cylinder
  double body_height = 0.3;  // m
  DiffDriveParams drive;
  OdometryErrorParams odometry;
};

struct World {
  std::string name;    // e.g. "two_rooms"
  std::string source;  // file (or source name) it came from
  std::vector<Wall> walls;
  std::vector<Box> boxes;
  std::vector<Hazard> hazards;
  std::vector<Room> rooms;  // in mapping order
  std::vector<Doorway> doorways;
  common::Pose2 base_start, explorer_start;

  RobotSpec base, explorer;
  LaserParams laser;            // on the base
  SensorTiming timing;          // drivers' latency and the robots' clocks
  CameraModel explorer_camera;  // forward-looking, fixed
  CameraModel base_camera{640, 480, 1.0471975511965976, 0.5, 0.0, {}};  // on a pan head
  Appearance appearance;
  bool camera_sees_fins = false;                   // draw the three-plane target in camera images
  std::shared_ptr<const TextureLibrary> textures;  // every texture the world names, loaded
  std::vector<Person> people;        // walking about in the current scene (camera only)
  std::vector<SceneVariant> scenes;  // variants the file declares (scene.h)
  std::string scene = "mapped";      // the scene shown (applyScene)
  std::vector<ScalarField> fields;   // properties of the floor the explorer's sensors read

  // All line segments that block motion, laser beams and line of sight (walls and box edges),
  // walls first in file order, then the four edges of each box.
  std::vector<std::pair<Eigen::Vector2d, Eigen::Vector2d>> blockingSegments() const;
  // Axis-aligned bounds of all walls and boxes (min, max).
  std::pair<Eigen::Vector2d, Eigen::Vector2d> bounds() const;
  // Index of the room containing p, or -1.
  int roomAt(const Eigen::Vector2d& p) const;
  // Distance from p to the nearest blocking segment.
  double clearance(const Eigen::Vector2d& p) const;
  // True when the open segment a-b crosses no blocking segment.
  bool lineOfSight(const Eigen::Vector2d& a, const Eigen::Vector2d& b) const;
  // Inside a box footprint.
  bool insideBox(const Eigen::Vector2d& p) const;
  // The field named `name`, or null.
  const ScalarField* field(const std::string& name) const;
};

// "tiny" -> <TETHER_WORLDS_DIR>/tiny.yaml; anything with a '/' or ending in .yaml is a path.
// Throws common::ParamError naming the file, entry and problem (unknown key, zero-length wall,
// missing texture file, a robot or base station inside a wall or box or outside every room,
// two fields of one name).
World loadWorld(const std::string& name_or_path);
// The same from YAML text; `source_name` is used in errors and relative texture_dir.
World worldFromYaml(const std::string& yaml_text, const std::string& source_name);
// The worlds shipped in sim/worlds (names without .yaml), sorted.
std::vector<std::string> worldNames();
// The directory holding the shipped worlds.
std::string worldsDir();

}  // namespace tether::sim
