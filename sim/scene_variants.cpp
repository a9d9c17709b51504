#include "sim/scene_variants.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <set>
#include <sstream>

#include "common/angle.h"
#include "common/param_reader.h"
#include "sim/geometry2d.h"

namespace tether::sim {

using common::ParamError;
using common::ParamReader;
namespace fs = std::filesystem;

common::Pose2 Person::poseAt(double t) const {
  double length = 0.0;
  for (size_t i = 1; i < path.size(); ++i) length += (path[i] - path[i - 1]).norm();
  if (path.empty()) return {};
  if (length <= 0.0) return {path[0].x(), path[0].y(), 0.0};
  // There and back: arc length s on a walk of 2 * length.
  double s = std::fmod(speed * (t + start_s), 2.0 * length);
  if (s < 0) s += 2.0 * length;
  const bool back = s > length;
  if (back) s = 2.0 * length - s;
  for (size_t i = 1; i < path.size(); ++i) {
    const Eigen::Vector2d e = path[i] - path[i - 1];
    const double l = e.norm();
    if (s <= l || i + 1 == path.size()) {
      const Eigen::Vector2d p = path[i - 1] + e * (l > 0 ? std::min(s, l) / l : 0.0);
      const double heading = std::atan2(e.y(), e.x()) + (back ? common::kPi : 0.0);
      return {p.x(), p.y(), heading};
    }
    s -= l;
  }
  return {path.back().x(), path.back().y(), 0.0};
}

std::vector<RobotBody> peopleAt(const World& world, double t) {
  std::vector<RobotBody> out;
  for (const Person& p : world.people) {
    RobotBody b;
    b.pose = p.poseAt(t);
    b.radius = p.radius;
    b.height = p.height;
    b.intensity = 0.5;
    b.texture = (world.textures && !p.texture.empty()) ? world.textures->find(p.texture) : nullptr;
    b.texture_scale = p.texture_scale;
    out.push_back(b);
  }
  return out;
}

namespace {

// The first of `candidates` in the texture directory that `used` does not hold ("" if none).
std::string firstAvailable(const TextureLibrary& lib, const std::vector<std::string>& candidates,
                           const std::set<std::string>& used) {
  for (const auto& c : candidates) {
    if (!used.count(c) && !lib.dir().empty() && fs::exists(fs::path(lib.dir()) / c)) return c;
  }
  return "";
}

// Whether a box at `box` keeps clear of the walls, the other boxes and the robots' places.
bool boxFits(const World& w, size_t index, const Box& box) {
  const auto c = box.corners();
  for (size_t i = 0; i < 4; ++i) {
    const Eigen::Vector2d a = c[i], b = c[(i + 1) % 4];
    for (const auto& wall : w.walls) {
      if (segmentsIntersect(a, b, wall.a, wall.b)) return false;
    }
    for (size_t k = 0; k < w.boxes.size(); ++k) {
      if (k == index) continue;
      const auto o = w.boxes[k].corners();
      for (size_t j = 0; j < 4; ++j) {
        if (segmentsIntersect(a, b, o[j], o[(j + 1) % 4])) return false;
      }
    }
  }
  std::vector<Eigen::Vector2d> places = {w.base_start.translation(),
                                         w.explorer_start.translation()};
  for (const auto& r : w.rooms) places.push_back(r.base_station.translation());
  for (const auto& p : places) {
    if (pointInPolygon(p, c)) return false;
    for (size_t i = 0; i < 4; ++i) {
      if (pointSegmentDistance(p, c[i], c[(i + 1) % 4]) < 0.5) return false;
    }
  }
  return w.roomAt(box.center) >= 0;
}

}  // namespace

SceneVariant deriveChangedScene(const World& w) {
  SceneVariant s;
  s.name = "changed";
  s.light_intensity = 0.8;
  s.light_azimuth = w.appearance.light_azimuth + 0.5 * common::kPi;
  const TextureLibrary empty("");
  const TextureLibrary& lib = w.textures ? *w.textures : empty;
  if (!w.rooms.empty()) {
    Eigen::Vector2d mid = Eigen::Vector2d::Zero();
    for (const auto& p : w.rooms[0].polygon) mid += p;
    mid /= static_cast<double>(w.rooms[0].polygon.size());
    // The centre of the ceiling panel (1.2 m x 2.4 m cells) nearest the room's middle.
    LampOff lamp;
    lamp.at = Eigen::Vector2d((std::floor(mid.x() / 1.2) + 0.5) * 1.2,
                              (std::floor(mid.y() / 2.4) + 0.5) * 2.4);
    s.lamps_off.push_back(lamp);
  }
  const std::string clothes = firstAvailable(lib, {"smarties.png", "cards.png"}, {});
  for (const auto& room : w.rooms) {
    Eigen::Vector2d lo = room.polygon[0], hi = room.polygon[0];
    for (const auto& p : room.polygon) {
      lo = lo.cwiseMin(p);
      hi = hi.cwiseMax(p);
    }
    const Eigen::Vector2d c = 0.5 * (lo + hi), half = 0.35 * (hi - lo);
    Person along, across;
    const bool wide = half.x() >= half.y();
    along.path = {c - (wide ? Eigen::Vector2d(half.x(), 0) : Eigen::Vector2d(0, half.y())),
                  c + (wide ? Eigen::Vector2d(half.x(), 0) : Eigen::Vector2d(0, half.y()))};
    across.path = {c - (wide ? Eigen::Vector2d(0, half.y()) : Eigen::Vector2d(half.x(), 0)),
                   c + (wide ? Eigen::Vector2d(0, half.y()) : Eigen::Vector2d(half.x(), 0))};
    along.speed = 1.0;
    across.speed = 0.8;
    across.start_s = 1.5;
    along.texture = across.texture = clothes;
    s.people.push_back(along);
    s.people.push_back(across);
  }
  for (size_t i = 0; i < w.boxes.size() && s.box_moves.empty(); ++i) {
    const Box& b = w.boxes[i];
    const Eigen::Vector2d ex(std::cos(b.angle), std::sin(b.angle));
    const Eigen::Vector2d ey(-ex.y(), ex.x());
    for (const Eigen::Vector2d& dir : std::vector<Eigen::Vector2d>{ex, -ex, ey, -ey}) {
      Box moved = b;
      moved.center += 0.3 * dir;
      if (boxFits(w, i, moved)) {
        s.box_moves.push_back({static_cast<int>(i), 0.3 * dir});
        break;
      }
    }
  }
  std::set<std::string> shown;
  for (const auto& wall : w.walls)
    for (const auto& p : wall.posters) shown.insert(p.texture);
  const std::string picture =
      firstAvailable(lib,
                     {"apple.jpg", "chicky_512.png", "sudoku.png", "messi5.jpg", "home.jpg",
                      "aero1.jpg", "graf3.png", "leuvenB.jpg", "pic2.png", "pic4.png"},
                     shown);
  for (size_t i = 0; i < w.walls.size() && s.poster_swaps.empty(); ++i) {
    if (!w.walls[i].posters.empty() && !picture.empty()) {
      s.poster_swaps.push_back({static_cast<int>(i), 0, picture});
    }
  }
  return s;
}

std::vector<std::string> sceneNames(const World& world) {
  std::vector<std::string> names = {"mapped"};
  for (const auto& s : world.scenes) names.push_back(s.name);
  if (std::find(names.begin(), names.end(), "changed") == names.end()) names.push_back("changed");
  return names;
}

namespace {

[[noreturn]] void sceneFail(const World& w, const std::string& scene, const std::string& what) {
  throw ParamError(w.source + ": scene '" + scene + "': " + what);
}

void loadTexture(const World& w, const std::string& scene, TextureLibrary& lib,
                 const std::string& name) {
  if (!name.empty() && !lib.load(name)) {
    sceneFail(w, scene, "texture file '" + name + "' cannot be read from '" + lib.dir() + "'");
  }
}

}  // namespace

void applyScene(World& w, const std::string& name) {
  if (name == "mapped") return;
  SceneVariant s;
  const auto it = std::find_if(w.scenes.begin(), w.scenes.end(),
                               [&](const SceneVariant& v) { return v.name == name; });
  if (it != w.scenes.end()) {
    s = *it;
  } else if (name == "changed") {
    s = deriveChangedScene(w);
  } else {
    std::string known;
    for (const auto& n : sceneNames(w)) known += (known.empty() ? "" : ", ") + n;
    sceneFail(w, name, "unknown scene (this world offers: " + known + ")");
  }
  auto lib = std::make_shared<TextureLibrary>(w.textures ? *w.textures : TextureLibrary(""));
  if (s.light_intensity) w.appearance.light_intensity = *s.light_intensity;
  if (s.light_azimuth) w.appearance.light_azimuth = *s.light_azimuth;
  for (const auto& l : s.lamps_off) w.appearance.lamps_off.push_back(l);
  for (const auto& p : s.people) {
    loadTexture(w, name, *lib, p.texture);
    w.people.push_back(p);
  }
  for (const auto& m : s.box_moves) {
    if (m.box < 0 || m.box >= static_cast<int>(w.boxes.size())) {
      sceneFail(w, name,
                "moves box " + std::to_string(m.box) + " but the world has " +
                    std::to_string(w.boxes.size()) + " boxes");
    }
    Box moved = w.boxes[m.box];
    moved.center += m.by;
    if (!boxFits(w, static_cast<size_t>(m.box), moved)) {
      sceneFail(w, name,
                "box " + std::to_string(m.box) +
                    " moved would overlap a wall, a box, a robot's start or a base "
                    "station (keep 0.5 m clear)");
    }
    w.boxes[m.box] = moved;
  }
  for (const auto& p : s.poster_swaps) {
    if (p.wall < 0 || p.wall >= static_cast<int>(w.walls.size()) || p.poster < 0 ||
        p.poster >= static_cast<int>(w.walls[p.wall].posters.size())) {
      sceneFail(w, name,
                "replaces poster " + std::to_string(p.poster) + " of wall " +
                    std::to_string(p.wall) + ", which does not exist");
    }
    loadTexture(w, name, *lib, p.texture);
    w.walls[p.wall].posters[p.poster].texture = p.texture;
  }
  w.textures = lib;
  w.scene = name;
}

namespace {

Eigen::Vector2d point(ParamReader& r, const std::string& key, const std::vector<double>& v) {
  if (v.size() != 2) r.fail(key, "must be [x, y] in metres");
  return {v[0], v[1]};
}

SceneVariant readScene(ParamReader& r, const std::string& name, const World& w,
                       TextureLibrary& lib) {
  SceneVariant s;
  s.name = name;
  if (r.has("light_intensity")) {
    double v = 1.0;
    r.read("light_intensity", v, 0.0, 10.0);
    s.light_intensity = v;
  }
  if (r.has("light_azimuth_deg")) {
    double deg = 0.0;
    r.read("light_azimuth_deg", deg, -360.0, 360.0);
    s.light_azimuth = common::deg2rad(deg);
  }
  for (ParamReader* e : r.list("lamps_off")) {
    LampOff l;
    std::vector<double> at;
    e->require("at", at);
    l.at = point(*e, "at", at);
    e->read("radius", l.radius, 0.1, 50.0);
    e->read("depth", l.depth, 0.0, 1.0);
    s.lamps_off.push_back(l);
  }
  for (ParamReader* e : r.list("people")) {
    Person p;
    const YAML::Node path = e->raw("path");
    if (!path || !path.IsSequence() || path.size() < 2) {
      e->fail("path", "must list at least two points [x, y]");
    }
    for (const auto& q : path) {
      if (!q.IsSequence() || q.size() != 2) e->fail("path", "points must be [x, y]");
      try {
        p.path.emplace_back(q[0].as<double>(), q[1].as<double>());
      } catch (const YAML::Exception&) {
        e->fail("path", "points must hold two numbers");
      }
    }
    e->read("speed", p.speed, 0.0, 10.0);
    e->read("start_s", p.start_s, -1e6, 1e6);
    e->read("radius", p.radius, 0.05, 1.0);
    e->read("height", p.height, 0.1, 3.0);
    e->read("texture", p.texture);
    e->read("texture_scale", p.texture_scale, 0.01, 100.0);
    if (!p.texture.empty() && !lib.load(p.texture)) {
      e->fail("texture",
              "names '" + p.texture + "', which cannot be read from '" + lib.dir() + "'");
    }
    s.people.push_back(p);
  }
  for (ParamReader* e : r.list("move_boxes")) {
    BoxMove m;
    e->require("box", m.box, 0, static_cast<int>(w.boxes.size()) - 1);
    std::vector<double> by;
    e->require("by", by);
    m.by = point(*e, "by", by);
    s.box_moves.push_back(m);
  }
  for (ParamReader* e : r.list("replace_posters")) {
    PosterSwap p;
    e->require("wall", p.wall, 0, static_cast<int>(w.walls.size()) - 1);
    e->require("poster", p.poster, 0,
               std::max(0, static_cast<int>(w.walls[p.wall].posters.size()) - 1));
    if (w.walls[p.wall].posters.empty()) e->fail("wall", "has no posters");
    e->require("texture", p.texture);
    if (!lib.load(p.texture)) {
      e->fail("texture",
              "names '" + p.texture + "', which cannot be read from '" + lib.dir() + "'");
    }
    s.poster_swaps.push_back(p);
  }
  return s;
}

}  // namespace

std::vector<SceneVariant> readScenes(ParamReader& r, const World& w, TextureLibrary& lib) {
  std::vector<SceneVariant> out;
  if (!r.node() || !r.node().IsMap()) return out;
  for (const auto& kv : r.node()) {
    const std::string name = kv.first.as<std::string>();
    if (name == "mapped")
      r.fail(name, "is the scene the file itself describes: choose another name");
    out.push_back(readScene(r.child(name), name, w, lib));
  }
  return out;
}

}  // namespace tether::sim
