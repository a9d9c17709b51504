#include "sim/world.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <sstream>

#include "common/angle.h"
#include "common/param_reader.h"
#include "sim/geometry2d.h"
#include "sim/scene_variants.h"

#ifndef TETHER_WORLDS_DIR
#define TETHER_WORLDS_DIR "sim/worlds"
#endif

namespace tether::sim {

using common::ParamError;
using common::ParamReader;
using common::Pose2;
namespace fs = std::filesystem;

std::vector<Eigen::Vector2d> Box::corners() const {
  const double c = std::cos(angle), s = std::sin(angle);
  const Eigen::Vector2d ex(c * 0.5 * size.x(), s * 0.5 * size.x());
  const Eigen::Vector2d ey(-s * 0.5 * size.y(), c * 0.5 * size.y());
  return {center - ex - ey, center + ex - ey, center + ex + ey, center - ex + ey};
}

bool Room::contains(const Eigen::Vector2d& p) const { return pointInPolygon(p, polygon); }

std::vector<std::pair<Eigen::Vector2d, Eigen::Vector2d>> World::blockingSegments() const {
  std::vector<std::pair<Eigen::Vector2d, Eigen::Vector2d>> out;
  out.reserve(walls.size() + 4 * boxes.size());
  for (const auto& w : walls) out.emplace_back(w.a, w.b);
  for (const auto& b : boxes) {
    const auto c = b.corners();
    for (int i = 0; i < 4; ++i) out.emplace_back(c[i], c[(i + 1) % 4]);
  }
  return out;
}

std::pair<Eigen::Vector2d, Eigen::Vector2d> World::bounds() const {
  Eigen::Vector2d lo(1e300, 1e300), hi(-1e300, -1e300);
  for (const auto& [a, b] : blockingSegments()) {
    lo = lo.cwiseMin(a).cwiseMin(b);
    hi = hi.cwiseMax(a).cwiseMax(b);
  }
  for (const auto& r : rooms) {
    for (const auto& p : r.polygon) {
      lo = lo.cwiseMin(p);
      hi = hi.cwiseMax(p);
    }
  }
  if (lo.x() > hi.x()) return {Eigen::Vector2d::Zero(), Eigen::Vector2d::Zero()};
  return {lo, hi};
}

int World::roomAt(const Eigen::Vector2d& p) const {
  for (std::size_t i = 0; i < rooms.size(); ++i) {
    if (rooms[i].contains(p)) return static_cast<int>(i);
  }
  return -1;
}

double World::clearance(const Eigen::Vector2d& p) const {
  double d = 1e300;
  for (const auto& [a, b] : blockingSegments()) d = std::min(d, pointSegmentDistance(p, a, b));
  return d;
}

bool World::lineOfSight(const Eigen::Vector2d& a, const Eigen::Vector2d& b) const {
  for (const auto& [p, q] : blockingSegments()) {
    if (segmentsIntersect(a, b, p, q)) return false;
  }
  return true;
}

bool World::insideBox(const Eigen::Vector2d& p) const {
  for (const auto& b : boxes) {
    if (pointInPolygon(p, b.corners())) return true;
  }
  return false;
}

const ScalarField* World::field(const std::string& field_name) const {
  for (const auto& f : fields) {
    if (f.name == field_name) return &f;
  }
  return nullptr;
}

namespace {

std::string describe(const Eigen::Vector2d& p) {
  std::ostringstream os;
  os << "(" << p.x() << ", " << p.y() << ")";
  return os.str();
}

Eigen::Vector2d readPoint(ParamReader& r, const std::string& key, bool required = true) {
  if (!r.has(key)) {
    if (required) r.fail(key, "is required but missing (expected [x, y] in metres)");
    r.raw(key);
    return Eigen::Vector2d::Zero();
  }
  std::vector<double> v;
  r.read(key, v);
  if (v.size() != 2)
    r.fail(key, "must be [x, y] (metres), got " + std::to_string(v.size()) + " numbers");
  return {v[0], v[1]};
}

// Poses are written [x, y, theta_deg] in the files.
Pose2 readPose(ParamReader& r, const std::string& key) {
  if (!r.has(key)) r.fail(key, "is required but missing (expected [x, y, theta_deg])");
  std::vector<double> v;
  r.read(key, v);
  if (v.size() != 3)
    r.fail(key, "must be [x, y, theta_deg], got " + std::to_string(v.size()) + " numbers");
  return {v[0], v[1], common::deg2rad(v[2])};
}

void readAngleDeg(ParamReader& r, const std::string& key, double& rad, double min_deg,
                  double max_deg) {
  double deg = common::rad2deg(rad);
  r.read(key, deg, min_deg, max_deg);
  rad = common::deg2rad(deg);
}

void readDrive(ParamReader& r, DiffDriveParams& p) {
  r.read("wheelbase", p.wheelbase, 0.05, 2.0);
  r.read("max_v", p.max_v, 0.0, 5.0);
  r.read("max_omega", p.max_omega, 0.0, 20.0);
  r.read("max_accel", p.max_accel, 1e-3, 100.0);
  r.read("max_alpha", p.max_alpha, 1e-3, 100.0);
  r.read("v_noise", p.v_noise, 0.0, 1.0);
  r.read("omega_noise", p.omega_noise, 0.0, 1.0);
  r.read("reject_v", p.reject_v, 0.0, 100.0);
  r.read("reject_omega", p.reject_omega, 0.0, 100.0);
}

void readOdometry(ParamReader& r, OdometryErrorParams& p) {
  r.read("left_scale", p.left_scale, 0.5, 1.5);
  r.read("right_scale", p.right_scale, 0.5, 1.5);
  r.read("wheelbase_scale", p.wheelbase_scale, 0.5, 1.5);
  r.read("sigma_wheel", p.sigma_wheel, 0.0, 1.0);
  r.read("sigma_turn", p.sigma_turn, 0.0, 1.0);
  r.read("slip_rate", p.slip_rate, 0.0, 100.0);
  r.read("slip_sigma", p.slip_sigma, 0.0, 1.0);
}

void readRobot(ParamReader& r, RobotSpec& spec, Pose2& start) {
  start = readPose(r, "start");
  r.read("radius", spec.radius, 0.05, 2.0);
  r.read("body_height", spec.body_height, 0.01, 3.0);
  readDrive(r.child("drive"), spec.drive);
  readOdometry(r.child("odometry"), spec.odometry);
}

void readCamera(ParamReader& r, CameraModel& c) {
  r.read("width", c.width, 16, 4096);
  r.read("height", c.height, 16, 4096);
  readAngleDeg(r, "hfov_deg", c.hfov, 5.0, 170.0);
  r.read("height_m", c.height_m, 0.01, 5.0);
  readAngleDeg(r, "tilt_deg", c.tilt, -30.0, 30.0);
  readCameraErrors(r, c.errors);
}

void needTexture(ParamReader& r, const std::string& key, const std::string& name,
                 TextureLibrary& lib) {
  if (name.empty()) return;
  if (lib.dir().empty()) {
    r.fail(key, "names texture file '" + name +
                    "' but no texture directory is known (set texture_dir in the world or "
                    "TETHER_TEXTURE_DIR; the textures are opencv-doc's sample images)");
  }
  if (!fs::exists(fs::path(lib.dir()) / name)) {
    r.fail(key, "names texture file '" + name + "' which does not exist in '" + lib.dir() + "'");
  }
  if (!lib.load(name)) r.fail(key, "texture file '" + name + "' is not a readable image");
}

void checkRobotPlace(const World& w, ParamReader& r, const std::string& key, const Pose2& p,
                     double radius, const std::string& what) {
  const Eigen::Vector2d t = p.translation();
  if (w.insideBox(t)) r.fail(key, what + " at " + describe(t) + " is inside a box");
  const double c = w.clearance(t);
  if (c < radius) {
    std::ostringstream os;
    os << what << " at " << describe(t) << " overlaps a wall or box (clearance " << c
       << " m < body radius " << radius << " m)";
    r.fail(key, os.str());
  }
  if (w.roomAt(t) < 0) r.fail(key, what + " at " + describe(t) + " is outside every room");
}

// texture_dir is relative to the world file; empty means the default directory.
std::shared_ptr<TextureLibrary> readTextureLibrary(ParamReader& r, const std::string& source) {
  std::string texture_dir;
  r.read("texture_dir", texture_dir);
  if (texture_dir.empty()) {
    texture_dir = defaultTextureDir();
  } else if (fs::path(texture_dir).is_relative()) {
    texture_dir = (fs::path(source).parent_path() / texture_dir).string();
  }
  return std::make_shared<TextureLibrary>(texture_dir);
}

void readAppearance(ParamReader& app, Appearance& a, TextureLibrary& lib) {
  app.read("ceiling_height", a.ceiling_height, 0.5, 20.0);
  app.read("floor_intensity", a.floor_intensity, 0.0, 1.0);
  app.read("ceiling_intensity", a.ceiling_intensity, 0.0, 1.0);
  app.read("floor_tile", a.floor_tile, 0.0, 10.0);
  app.read("floor_texture", a.floor_texture);
  app.read("floor_texture_scale", a.floor_texture_scale, 0.01, 100.0);
  readAngleDeg(app, "light_azimuth_deg", a.light_azimuth, -360.0, 360.0);
  app.read("ceiling_lights", a.ceiling_lights);
  needTexture(app, "floor_texture", a.floor_texture, lib);
}

Poster readPoster(ParamReader& pr, const Wall& wall, double len, TextureLibrary& lib) {
  Poster p;
  pr.require("at", p.at, 0.0, len);
  pr.require("texture", p.texture);
  pr.read("width", p.width, 0.01, len);
  pr.read("bottom", p.bottom, 0.0, wall.height);
  pr.read("height", p.height, 0.01, wall.height);
  pr.read("contrast", p.contrast, 0.0, 2.0);
  if (p.at + p.width > len + 1e-9) pr.fail("width", "makes the poster run past the wall's end");
  if (p.bottom + p.height > wall.height + 1e-9)
    pr.fail("height", "makes the poster run above the wall");
  needTexture(pr, "texture", p.texture, lib);
  return p;
}

Wall readWall(ParamReader& e, TextureLibrary& lib) {
  Wall wall;
  wall.a = readPoint(e, "a");
  wall.b = readPoint(e, "b");
  e.read("height", wall.height, 0.01, 20.0);
  e.read("texture", wall.texture);
  e.read("texture_scale", wall.texture_scale, 0.01, 100.0);
  e.read("intensity", wall.intensity, 0.0, 1.0);
  if ((wall.b - wall.a).norm() < 1e-6) {
    e.fail("b", "equals a " + describe(wall.a) + ": zero-length wall");
  }
  needTexture(e, "texture", wall.texture, lib);
  const double len = (wall.b - wall.a).norm();
  for (ParamReader* pr : e.list("posters")) wall.posters.push_back(readPoster(*pr, wall, len, lib));
  return wall;
}

Box readBox(ParamReader& e, TextureLibrary& lib) {
  Box b;
  b.center = readPoint(e, "center");
  b.size = readPoint(e, "size");
  readAngleDeg(e, "angle_deg", b.angle, -360.0, 360.0);
  e.read("height", b.height, 0.01, 20.0);
  e.read("texture", b.texture);
  e.read("intensity", b.intensity, 0.0, 1.0);
  e.read("texture_scale", b.texture_scale, 0.01, 100.0);
  if (b.size.x() < 0.01 || b.size.y() < 0.01)
    e.fail("size", "must be at least 0.01 m on each side");
  needTexture(e, "texture", b.texture, lib);
  return b;
}

Hazard readHazard(ParamReader& e) {
  Hazard h;
  h.a = readPoint(e, "a");
  h.b = readPoint(e, "b");
  double deg = 0.0;
  e.require("heading_jolt_deg", deg, -90.0, 90.0);
  h.heading_jolt = common::deg2rad(deg);
  if ((h.b - h.a).norm() < 1e-6) e.fail("b", "equals a: zero-length hazard");
  return h;
}

Room readRoom(ParamReader& e) {
  Room room;
  e.require("name", room.name);
  const YAML::Node poly = e.raw("polygon");
  if (!poly || !poly.IsSequence() || poly.size() < 3) {
    e.fail("polygon", "must be a list of at least 3 points [x, y]");
  }
  for (std::size_t i = 0; i < poly.size(); ++i) {
    if (!poly[i].IsSequence() || poly[i].size() != 2) {
      e.fail("polygon", "point " + std::to_string(i) + " must be [x, y]");
    }
    try {
      room.polygon.emplace_back(poly[i][0].as<double>(), poly[i][1].as<double>());
    } catch (const YAML::Exception&) {
      e.fail("polygon", "point " + std::to_string(i) + " must hold two numbers");
    }
  }
  if (signedArea2(room.polygon) <= 0)
    e.fail("polygon", "must be counter-clockwise with positive area");
  room.base_station = readPose(e, "base_station");
  return room;
}

// Walls, boxes, hazards, doorways and rooms; returns the room readers for the later checks.
std::vector<ParamReader*> readGeometry(ParamReader& r, World& w, TextureLibrary& lib) {
  for (ParamReader* e : r.list("walls")) w.walls.push_back(readWall(*e, lib));
  for (ParamReader* e : r.list("boxes")) w.boxes.push_back(readBox(*e, lib));
  for (ParamReader* e : r.list("hazards")) w.hazards.push_back(readHazard(*e));
  for (ParamReader* e : r.list("doorways")) {
    Doorway d;
    d.center = readPoint(*e, "center");
    e->require("width", d.width, 0.1, 20.0);
    w.doorways.push_back(d);
  }
  std::vector<ParamReader*> room_readers = r.list("rooms");
  if (room_readers.empty()) r.fail("rooms", "must list at least one room (free floor polygon)");
  for (ParamReader* e : room_readers) w.rooms.push_back(readRoom(*e));
  return room_readers;
}

// Semantic checks, each naming the entry.
void checkPlaces(const World& w, ParamReader& r, const std::vector<ParamReader*>& room_readers) {
  checkRobotPlace(w, r.child("base"), "start", w.base_start, w.base.radius, "the base");
  checkRobotPlace(w, r.child("explorer"), "start", w.explorer_start, w.explorer.radius,
                  "the explorer");
  for (std::size_t i = 0; i < w.rooms.size(); ++i) {
    checkRobotPlace(w, *room_readers[i], "base_station", w.rooms[i].base_station, w.base.radius,
                    "the base station of room '" + w.rooms[i].name + "'");
  }
  if ((w.base_start.translation() - w.explorer_start.translation()).norm() <
      w.base.radius + w.explorer.radius) {
    r.fail("explorer", "start overlaps the base's start");
  }
}

World parse(ParamReader& r, const std::string& source) {
  World w;
  w.source = source;
  w.name = fs::path(source).stem().string();
  r.read("name", w.name);
  auto lib = readTextureLibrary(r, source);
  readAppearance(r.child("appearance"), w.appearance, *lib);
  const std::vector<ParamReader*> room_readers = readGeometry(r, w, *lib);

  readRobot(r.child("base"), w.base, w.base_start);
  readRobot(r.child("explorer"), w.explorer, w.explorer_start);
  if (!r.has("base")) r.fail("base", "is required (start pose and body of the base robot)");
  if (!r.has("explorer")) r.fail("explorer", "is required (start pose and body of the explorer)");
  readLaserParams(r.child("laser"), w.laser);
  readSensorTiming(r.child("timing"), w.timing);
  readCamera(r.child("explorer_camera"), w.explorer_camera);
  readCamera(r.child("base_camera"), w.base_camera);
  r.read("camera_sees_fins", w.camera_sees_fins);
  w.scenes = readScenes(r.child("scenes"), w, *lib);
  for (ParamReader* e : r.list("fields")) {
    ScalarField f = readScalarField(*e);
    if (w.field(f.name)) e->fail("name", "'" + f.name + "' names a second field");
    w.fields.push_back(std::move(f));
  }
  r.finish();

  checkPlaces(w, r, room_readers);
  w.textures = lib;
  return w;
}

}  // namespace

World worldFromYaml(const std::string& yaml_text, const std::string& source_name) {
  ParamReader r = ParamReader::fromString(yaml_text, source_name);
  return parse(r, source_name);
}

std::string worldsDir() { return TETHER_WORLDS_DIR; }

World loadWorld(const std::string& name_or_path) {
  std::string file = name_or_path;
  const bool is_path =
      name_or_path.find('/') != std::string::npos ||
      (name_or_path.size() > 5 && name_or_path.compare(name_or_path.size() - 5, 5, ".yaml") == 0);
  if (!is_path) file = worldsDir() + "/" + name_or_path + ".yaml";
  if (!fs::exists(file)) {
    std::string known;
    for (const auto& n : worldNames()) known += (known.empty() ? "" : ", ") + n;
    throw ParamError(file + ": world file not found (shipped worlds: " + known + ")");
  }
  ParamReader r = ParamReader::fromFile(file);
  return parse(r, file);
}

std::vector<std::string> worldNames() {
  std::vector<std::string> out;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(worldsDir(), ec)) {
    if (e.path().extension() == ".yaml") out.push_back(e.path().stem().string());
  }
  std::sort(out.begin(), out.end());
  return out;
}

}  // namespace tether::sim
