#include "property/field_grid_file.h"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <stdexcept>

#include "common/param_reader.h"

namespace tether::property {
namespace {

namespace fs = std::filesystem;
constexpr double kSteps = 65535.0;

struct Scaling {
  double offset = 0.0, scale = 1.0;
};

Scaling writeImage(const Eigen::MatrixXd& m, const fs::path& file) {
  Scaling s;
  s.offset = m.minCoeff();
  const double span = m.maxCoeff() - s.offset;
  s.scale = span > 0 ? span / kSteps : 1.0;
  cv::Mat img(static_cast<int>(m.rows()), static_cast<int>(m.cols()), CV_16UC1);
  for (int iy = 0; iy < img.rows; ++iy) {
    for (int ix = 0; ix < img.cols; ++ix) {
      const double v = std::round((m(iy, ix) - s.offset) / s.scale);
      img.at<uint16_t>(img.rows - 1 - iy, ix) = static_cast<uint16_t>(std::clamp(v, 0.0, kSteps));
    }
  }
  if (!cv::imwrite(file.string(), img)) throw std::runtime_error("cannot write " + file.string());
  return s;
}

Eigen::MatrixXd readImage(common::ParamReader& r, const fs::path& dir, int& w, int& h) {
  std::string image;
  Scaling s;
  r.require("image", image);
  r.require("offset", s.offset);
  r.require("scale", s.scale, 0.0);
  const fs::path file = fs::path(image).is_absolute() ? fs::path(image) : dir / image;
  const cv::Mat img = cv::imread(file.string(), cv::IMREAD_UNCHANGED);
  if (img.empty() || img.type() != CV_16UC1) {
    r.fail("image", "'" + file.string() + "' is not a readable 16-bit grey image");
  }
  if (w >= 0 && (img.cols != w || img.rows != h)) {
    r.fail("image", "'" + file.string() + "' differs in size from the mean image");
  }
  w = img.cols;
  h = img.rows;
  Eigen::MatrixXd m(h, w);
  for (int iy = 0; iy < h; ++iy) {
    for (int ix = 0; ix < w; ++ix) {
      m(iy, ix) = s.offset + s.scale * img.at<uint16_t>(h - 1 - iy, ix);
    }
  }
  return m;
}

}  // namespace

std::string saveFieldGrid(const FieldGrid& g, const std::string& dir, const std::string& name) {
  if (g.mean.size() == 0) throw std::runtime_error("field grid '" + name + "' is empty");
  fs::create_directories(dir);
  const Scaling m = writeImage(g.mean, fs::path(dir) / (name + "_mean.pgm"));
  const Scaling s = writeImage(g.sd, fs::path(dir) / (name + "_sd.pgm"));
  const fs::path yaml = fs::path(dir) / (name + ".yaml");
  std::ofstream out(yaml);
  out.precision(10);
  out << "format: tether_field_grid 1\nproperty: " << g.property << "\nunits: \"" << g.units
      << "\"\nresolution: " << g.resolution << "\norigin: [" << g.origin.x() << ", " << g.origin.y()
      << ", 0]\nmean: {image: " << name << "_mean.pgm, offset: " << m.offset
      << ", scale: " << m.scale << "}\nsd: {image: " << name << "_sd.pgm, offset: " << s.offset
      << ", scale: " << s.scale << "}\n";
  if (!out) throw std::runtime_error("cannot write " + yaml.string());
  return yaml.string();
}

FieldGrid loadFieldGrid(const std::string& yaml_path) {
  common::ParamReader r = [&] {
    try {
      return common::ParamReader::fromFile(yaml_path);
    } catch (const common::ParamError& e) {
      throw std::runtime_error(e.what());
    }
  }();
  try {
    FieldGrid g;
    std::string format;
    r.require("format", format);
    if (format != "tether_field_grid 1") {
      r.fail("format", "is '" + format + "', expected 'tether_field_grid 1'");
    }
    r.require("property", g.property);
    r.read("units", g.units);
    r.require("resolution", g.resolution, 1e-6, 1e6);
    std::vector<double> origin;
    r.require("origin", origin);
    if (origin.size() != 3 || origin[2] != 0.0) r.fail("origin", "must be [x, y, 0]");
    g.origin = {origin[0], origin[1]};
    const fs::path dir = fs::path(yaml_path).parent_path();
    int w = -1, h = -1;
    g.mean = readImage(r.child("mean"), dir, w, h);
    g.sd = readImage(r.child("sd"), dir, w, h);
    r.finish();
    return g;
  } catch (const common::ParamError& e) {
    throw std::runtime_error(e.what());
  }
}

}  // namespace tether::property
