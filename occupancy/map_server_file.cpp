#include "occupancy/map_server_file.h"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <set>
#include <sstream>
#include <stdexcept>

namespace tether::occupancy {

namespace fs = std::filesystem;

namespace {

struct MapServerHeader {
  std::string image;
  double resolution = 0.0;
  double origin_x = 0.0, origin_y = 0.0, origin_yaw = 0.0;
  bool negate = false;
  double occupied_thresh = 0.65, free_thresh = 0.196;
  std::string mode = "trinary";
};

[[noreturn]] void fail(const std::string& file, const std::string& what) {
  throw std::runtime_error("floor plan " + file + ": " + what);
}

template <typename T>
T scalar(const YAML::Node& root, const std::string& key, const std::string& file) {
  try {
    return root[key].as<T>();
  } catch (const YAML::Exception&) {
    fail(file, "key '" + key + "' has an unusable value '" + YAML::Dump(root[key]) + "'");
  }
}

MapServerHeader readHeader(const std::string& file) {
  YAML::Node root;
  try {
    root = YAML::LoadFile(file);
  } catch (const YAML::BadFile&) {
    fail(file, "cannot be read");
  } catch (const YAML::Exception& e) {
    fail(file, std::string("is not valid YAML: ") + e.what());
  }
  if (!root.IsMap()) fail(file, "expected a mapping of the map-server keys");
  const std::set<std::string> known = {"image",           "resolution",  "origin", "negate",
                                       "occupied_thresh", "free_thresh", "mode"};
  for (const auto& kv : root) {
    if (!kv.first.IsScalar()) fail(file, "has a key that is a list or mapping, not a key name");
    const std::string k = kv.first.Scalar();
    if (!known.count(k)) fail(file, "unknown key '" + k + "'");
  }
  for (const char* k : {"image", "resolution", "origin", "occupied_thresh", "free_thresh"}) {
    if (!root[k]) fail(file, std::string("key '") + k + "' is required but missing");
  }
  MapServerHeader h;
  h.image = scalar<std::string>(root, "image", file);
  h.resolution = scalar<double>(root, "resolution", file);
  if (!(h.resolution > 0.0) || !std::isfinite(h.resolution))
    fail(file, "key 'resolution' must be a positive number of metres, got " +
                   std::to_string(h.resolution));
  const auto origin = scalar<std::vector<double>>(root, "origin", file);
  if (origin.size() != 3) fail(file, "key 'origin' must be [x, y, yaw]");
  h.origin_x = origin[0];
  h.origin_y = origin[1];
  h.origin_yaw = origin[2];
  if (!std::isfinite(h.origin_x) || !std::isfinite(h.origin_y) || std::abs(h.origin_yaw) > 1e-9)
    fail(file, "key 'origin' must be finite with yaw 0 (rotated floor plans are not supported)");
  if (root["negate"]) {
    const int n = scalar<int>(root, "negate", file);
    if (n != 0 && n != 1) fail(file, "key 'negate' must be 0 or 1, got " + std::to_string(n));
    h.negate = n == 1;
  }
  h.occupied_thresh = scalar<double>(root, "occupied_thresh", file);
  h.free_thresh = scalar<double>(root, "free_thresh", file);
  if (!(h.free_thresh >= 0.0 && h.free_thresh < h.occupied_thresh && h.occupied_thresh <= 1.0))
    fail(file, "need 0 <= free_thresh < occupied_thresh <= 1, got free_thresh " +
                   std::to_string(h.free_thresh) + ", occupied_thresh " +
                   std::to_string(h.occupied_thresh));
  if (root["mode"]) h.mode = scalar<std::string>(root, "mode", file);
  if (h.mode != "trinary" && h.mode != "scale" && h.mode != "raw")
    fail(file, "key 'mode' must be trinary, scale or raw, got '" + h.mode + "'");
  return h;
}

int8_t cellValue(int v, const MapServerHeader& h) {
  if (h.mode == "raw") return v > 100 ? OccupancyGrid::kUnknown : static_cast<int8_t>(v);
  const double p = h.negate ? v / 255.0 : (255.0 - v) / 255.0;
  if (p > h.occupied_thresh) return OccupancyGrid::kOccupied;
  if (p < h.free_thresh) return OccupancyGrid::kFree;
  if (h.mode == "trinary") return OccupancyGrid::kUnknown;
  return static_cast<int8_t>(
      std::lround(99.0 * (p - h.free_thresh) / (h.occupied_thresh - h.free_thresh)));
}

}  // namespace

OccupancyGrid loadMapServerFile(const std::string& yaml_path) {
  const MapServerHeader h = readHeader(yaml_path);
  fs::path image = h.image;
  if (image.is_relative()) image = fs::path(yaml_path).parent_path() / image;
  const cv::Mat img = cv::imread(image.string(), cv::IMREAD_GRAYSCALE);
  if (img.empty())
    fail(yaml_path, "key 'image': cannot read image '" + image.string() + "' (PGM or PNG)");
  OccupancyGrid grid(img.cols, img.rows, h.resolution, {h.origin_x, h.origin_y});
  for (int r = 0; r < img.rows; ++r) {
    const int j = img.rows - 1 - r;  // the image's top row is the largest y
    for (int i = 0; i < img.cols; ++i) grid.at(i, j) = cellValue(img.at<uint8_t>(r, i), h);
  }
  return grid;
}

std::string saveMapServerFile(const OccupancyGrid& grid, const std::string& dir,
                              const std::string& name) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  cv::Mat img(grid.height, grid.width, CV_8UC1);
  for (int j = 0; j < grid.height; ++j) {
    for (int i = 0; i < grid.width; ++i) {
      const uint8_t v = grid.freeCell(i, j) ? 254 : grid.occupiedCell(i, j) ? 0 : 205;
      img.at<uint8_t>(grid.height - 1 - j, i) = v;
    }
  }
  const fs::path pgm = fs::path(dir) / (name + ".pgm");
  const fs::path yaml = fs::path(dir) / (name + ".yaml");
  if (!cv::imwrite(pgm.string(), img)) throw std::runtime_error("cannot write " + pgm.string());
  std::ofstream out(yaml);
  out.precision(10);
  out << "image: " << name << ".pgm\nresolution: " << grid.resolution << "\norigin: ["
      << grid.origin.x() << ", " << grid.origin.y() << ", 0.0]\nnegate: 0\n"
      << "occupied_thresh: 0.65\nfree_thresh: 0.196\nmode: trinary\n";
  if (!out) throw std::runtime_error("cannot write " + yaml.string());
  return yaml.string();
}

}  // namespace tether::occupancy
