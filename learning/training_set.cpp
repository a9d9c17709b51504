#include "learning/training_set.h"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <opencv2/imgcodecs.hpp>
#include <sstream>

#include "common/angle.h"

namespace tether::learning {
namespace {

namespace fs = std::filesystem;

std::vector<std::string> splitCsv(const std::string& line) {
  std::vector<std::string> out;
  std::string cell;
  std::istringstream s(line);
  while (std::getline(s, cell, ',')) {
    // Trim blanks and a trailing CR (files written on Windows).
    const auto b = cell.find_first_not_of(" \t\r");
    const auto e = cell.find_last_not_of(" \t\r");
    out.push_back(b == std::string::npos ? "" : cell.substr(b, e - b + 1));
  }
  if (!line.empty() && line.back() == ',') out.push_back("");
  return out;
}

class CsvTable {
 public:
  CsvTable(const std::string& file, const std::vector<std::string>& required) : file_(file) {
    std::ifstream in(file);
    if (!in) throw TrainingSetError("cannot open '" + file + "'");
    std::string line;
    if (!std::getline(in, line)) throw TrainingSetError("'" + file + "' is empty (no header)");
    header_ = splitCsv(line);
    for (size_t i = 0; i < header_.size(); ++i) col_[header_[i]] = static_cast<int>(i);
    for (const auto& r : required) {
      if (!col_.count(r)) throw TrainingSetError("'" + file + "': header lacks column '" + r + "'");
    }
    int lineno = 1;
    while (std::getline(in, line)) {
      ++lineno;
      if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
      auto cells = splitCsv(line);
      if (cells.size() != header_.size()) {
        throw TrainingSetError("'" + file + "' line " + std::to_string(lineno) + ": " +
                               std::to_string(cells.size()) + " fields, header has " +
                               std::to_string(header_.size()));
      }
      rows_.push_back(std::move(cells));
      lines_.push_back(lineno);
    }
  }
  size_t size() const { return rows_.size(); }
  bool has(const std::string& c) const { return col_.count(c) > 0; }
  const std::string& text(size_t row, const std::string& c) const { return rows_[row][col_.at(c)]; }
  double number(size_t row, const std::string& c) const {
    const std::string& t = text(row, c);
    size_t used = 0;
    double v = 0.0;
    try {
      v = std::stod(t, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used != t.size() || t.empty() || !std::isfinite(v)) {
      throw TrainingSetError("'" + file_ + "' line " + std::to_string(lines_[row]) + ": field '" +
                             c + "' = '" + t + "' is not a finite number");
    }
    return v;
  }
  long long integer(size_t row, const std::string& c) const {
    const double v = number(row, c);
    if (v != std::floor(v)) {
      throw TrainingSetError("'" + file_ + "' line " + std::to_string(lines_[row]) + ": field '" +
                             c + "' = '" + text(row, c) + "' is not an integer");
    }
    return static_cast<long long>(v);
  }
  int line(size_t row) const { return lines_[row]; }

 private:
  std::string file_;
  std::vector<std::string> header_;
  std::map<std::string, int> col_;
  std::vector<std::vector<std::string>> rows_;
  std::vector<int> lines_;
};

cv::Mat readGray(const fs::path& path, const std::string& index, int line) {
  if (!fs::exists(path)) {
    throw TrainingSetError("'" + index + "' line " + std::to_string(line) + ": image '" +
                           path.string() + "' does not exist");
  }
  cv::Mat img = cv::imread(path.string(), cv::IMREAD_GRAYSCALE);
  if (img.empty()) {
    throw TrainingSetError("'" + index + "' line " + std::to_string(line) + ": image '" +
                           path.string() + "' cannot be decoded");
  }
  return img;
}

TrainingSet loadTable(const fs::path& index, const fs::path& image_dir, bool session,
                      const LoadProgress& progress) {
  std::vector<std::string> required = {"file", "x", "y", "theta"};
  if (session) required.push_back("heading_id");
  const CsvTable t(index.string(), required);
  if (t.size() == 0) throw TrainingSetError("'" + index.string() + "' lists no images");
  TrainingSet set;
  for (size_t r = 0; r < t.size(); ++r) {
    TrainingImage ti;
    const fs::path file = image_dir / t.text(r, "file");
    ti.image = readGray(file, index.string(), t.line(r));
    ti.pose = common::Pose2(t.number(r, "x"), t.number(r, "y"), t.number(r, "theta"));
    if (t.has("heading_id") && !t.text(r, "heading_id").empty()) {
      ti.heading_id = static_cast<int>(t.integer(r, "heading_id"));
    }
    if (t.has("utime")) ti.utime = t.integer(r, "utime");
    ti.source = file.string();
    if (!set.images.empty() && ti.image.size() != set.images.front().image.size()) {
      throw TrainingSetError("'" + index.string() + "' line " + std::to_string(t.line(r)) +
                             ": image '" + file.string() + "' is " + std::to_string(ti.image.cols) +
                             "x" + std::to_string(ti.image.rows) + ", the first image is " +
                             std::to_string(set.images.front().image.cols) + "x" +
                             std::to_string(set.images.front().image.rows));
    }
    set.images.push_back(std::move(ti));
    if (progress) progress(r + 1, t.size());
  }
  return set;
}

}  // namespace

TrainingSet loadSessionDir(const std::string& dir, const LoadProgress& progress) {
  const fs::path captures = fs::path(dir) / "captures";
  return loadTable(captures / "index.csv", captures, true, progress);
}

TrainingSet loadImagesDir(const std::string& dir, const LoadProgress& progress) {
  return loadTable(fs::path(dir) / "poses.csv", fs::path(dir), false, progress);
}

std::vector<HeadingGroup> groupByHeading(const std::vector<TrainingImage>& images,
                                         int world_headings) {
  if (world_headings < 1) throw std::invalid_argument("groupByHeading: world_headings < 1");
  bool all_ids = !images.empty();
  for (const auto& im : images) all_ids = all_ids && im.heading_id >= 0;
  // A heading id names a viewing direction only if its images look one way: a session that
  // captures "forward" at each waypoint has heading_id 0 in every direction of travel.
  if (all_ids) {
    std::map<int, std::pair<double, double>> sums;  // id -> (sum sin, sum cos)
    for (const auto& im : images) {
      sums[im.heading_id].first += std::sin(im.pose.theta);
      sums[im.heading_id].second += std::cos(im.pose.theta);
    }
    for (const auto& im : images) {
      const auto& [sn, cs] = sums[im.heading_id];
      if (std::abs(common::angleDiff(im.pose.theta, std::atan2(sn, cs))) > common::deg2rad(25.0)) {
        all_ids = false;
        break;
      }
    }
  }
  std::map<int, HeadingGroup> groups;
  const double step = 2.0 * common::kPi / world_headings;
  for (size_t i = 0; i < images.size(); ++i) {
    int id = images[i].heading_id;
    if (!all_ids) {
      const double t = std::fmod(images[i].pose.theta + 2.0 * common::kPi, 2.0 * common::kPi);
      id = static_cast<int>(std::lround(t / step)) % world_headings;
    }
    HeadingGroup& g = groups[id];
    g.heading_id = id;
    g.members.push_back(static_cast<int>(i));
  }
  std::vector<HeadingGroup> out;
  for (auto& [id, g] : groups) {
    double s = 0.0, c = 0.0;
    for (int m : g.members) {
      s += std::sin(images[m].pose.theta);
      c += std::cos(images[m].pose.theta);
    }
    g.reference_theta = std::atan2(s, c);
    for (int m : g.members) {
      g.max_deviation = std::max(
          g.max_deviation, std::abs(common::angleDiff(images[m].pose.theta, g.reference_theta)));
    }
    out.push_back(std::move(g));
  }
  return out;
}

void undistortTrainingSet(TrainingSet& set, const common::CameraCalibration& calibration) {
  if (set.calibration) {
    throw TrainingSetError("undistortTrainingSet: the images are already undistorted (with " +
                           set.calibration->source + ")");
  }
  const common::CameraIntrinsics k = common::undistortedIntrinsics(calibration);
  const common::Undistorter undistort(calibration, k);
  for (TrainingImage& t : set.images) {
    if (t.image.cols != calibration.width || t.image.rows != calibration.height) {
      throw TrainingSetError("'" + t.source + "' is " + std::to_string(t.image.cols) + "x" +
                             std::to_string(t.image.rows) + " but the calibration (" +
                             calibration.source + ") is for " + std::to_string(calibration.width) +
                             "x" + std::to_string(calibration.height));
    }
    t.image = undistort(t.image);
  }
  set.camera = landmarks::CameraInfo::of(calibration.width, calibration.height, k);
  set.calibration = calibration;
}

}  // namespace tether::learning
