#include "datasets/mrclam_dataset.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>

#include "common/angle.h"

namespace tether::datasets {

namespace fs = std::filesystem;
using common::Pose2;

namespace {

// Reads the numeric rows of one file: '#' lines and blank lines are skipped; every other line
// must hold exactly `columns` numbers.
struct Row {
  int line;
  std::vector<double> v;
};

std::vector<Row> readRows(const fs::path& path, size_t columns, const char* what) {
  std::ifstream in(path);
  if (!in) throw MrclamError(path.string() + ": cannot open (" + what + " file missing?)");
  std::vector<Row> rows;
  std::string text;
  int line = 0;
  while (std::getline(in, text)) {
    ++line;
    const auto first = text.find_first_not_of(" \t\r");
    if (first == std::string::npos || text[first] == '#') continue;
    std::istringstream ss(text);
    Row r{line, {}};
    std::string tok;
    while (ss >> tok) {
      char* end = nullptr;
      const double x = std::strtod(tok.c_str(), &end);
      if (end == tok.c_str() || *end != '\0' || !std::isfinite(x)) {
        throw MrclamError(path.string() + ":" + std::to_string(line) + ": '" + tok +
                          "' is not a number (" + what + " row)");
      }
      r.v.push_back(x);
    }
    if (r.v.size() != columns) {
      throw MrclamError(path.string() + ":" + std::to_string(line) + ": expected " +
                        std::to_string(columns) + " columns (" + what + "), got " +
                        std::to_string(r.v.size()));
    }
    rows.push_back(std::move(r));
  }
  return rows;
}

int64_t toUtime(double seconds) { return std::llround(seconds * 1e6); }

int toInt(const fs::path& path, const Row& r, size_t col, const char* field) {
  const double x = r.v[col];
  if (x != std::floor(x) || std::fabs(x) > 1e9) {
    throw MrclamError(path.string() + ":" + std::to_string(r.line) + ": " + field +
                      " must be an integer, got " + std::to_string(x));
  }
  return static_cast<int>(x);
}

void checkTimeOrder(const fs::path& path, const std::vector<Row>& rows) {
  for (size_t k = 1; k < rows.size(); ++k) {
    if (rows[k].v[0] < rows[k - 1].v[0]) {
      throw MrclamError(path.string() + ":" + std::to_string(rows[k].line) +
                        ": time goes backwards (" + std::to_string(rows[k].v[0]) + " after " +
                        std::to_string(rows[k - 1].v[0]) + ")");
    }
  }
}

}  // namespace

int64_t MrclamDataset::misreads() const {
  int64_t n = 0;
  for (const auto& r : robots) n += r.misreads;
  return n;
}

size_t MrclamDataset::numMeasurements() const {
  size_t n = 0;
  for (const auto& r : robots) n += r.measurements.size();
  return n;
}

MrclamDataset loadMrclam(const std::string& directory, const MrclamLoadOptions& options) {
  const fs::path dir(directory);
  if (!fs::is_directory(dir)) throw MrclamError(directory + ": not a directory (MRCLAM dataset)");
  MrclamDataset ds;
  ds.directory = directory;

  const fs::path barcodes = dir / "Barcodes.dat";
  for (const Row& r : readRows(barcodes, 2, "subject barcode")) {
    const int subject = toInt(barcodes, r, 0, "subject");
    const int barcode = toInt(barcodes, r, 1, "barcode");
    if (!ds.barcode_to_subject.emplace(barcode, subject).second) {
      throw MrclamError(barcodes.string() + ":" + std::to_string(r.line) + ": barcode " +
                        std::to_string(barcode) + " listed twice");
    }
  }
  const fs::path lm = dir / "Landmark_Groundtruth.dat";
  for (const Row& r : readRows(lm, 5, "subject x y sx sy")) {
    const int subject = toInt(lm, r, 0, "subject");
    ds.landmarks[subject] = MrclamLandmark{subject, {r.v[1], r.v[2]}, {r.v[3], r.v[4]}};
  }

  for (int n = 1;; ++n) {
    const std::string name = "Robot" + std::to_string(n);
    const fs::path odo = dir / (name + "_Odometry.dat");
    const fs::path meas = dir / (name + "_Measurement.dat");
    const fs::path gt = dir / (name + "_Groundtruth.dat");
    if (!fs::exists(odo) && !fs::exists(meas) && !fs::exists(gt)) break;
    MrclamRobot robot;
    robot.subject = n;
    robot.name = name;
    auto odo_rows = readRows(odo, 3, "time v omega");
    checkTimeOrder(odo, odo_rows);
    for (const Row& r : odo_rows) robot.odometry.push_back({toUtime(r.v[0]), r.v[1], r.v[2]});
    auto meas_rows = readRows(meas, 4, "time barcode range bearing");
    checkTimeOrder(meas, meas_rows);
    for (const Row& r : meas_rows) {
      const int barcode = toInt(meas, r, 1, "barcode");
      const auto it = ds.barcode_to_subject.find(barcode);
      if (it == ds.barcode_to_subject.end()) {
        ++robot.misreads;
        continue;
      }
      robot.measurements.push_back({toUtime(r.v[0]), barcode, it->second, r.v[2], r.v[3]});
    }
    auto gt_rows = readRows(gt, 4, "time x y heading");
    checkTimeOrder(gt, gt_rows);
    for (const Row& r : gt_rows) {
      robot.groundtruth.push_back({toUtime(r.v[0]), Pose2(r.v[1], r.v[2], r.v[3])});
    }
    ds.robots.push_back(std::move(robot));
  }
  if (ds.robots.empty()) {
    throw MrclamError((dir / "Robot1_Odometry.dat").string() +
                      ": missing (no robot files in the MRCLAM dataset directory)");
  }
  // Subjects 1..N must be the robots, the others landmarks with ground truth.
  for (const auto& [subject, lmk] : ds.landmarks) {
    if (ds.isRobot(subject)) {
      throw MrclamError(lm.string() + ": subject " + std::to_string(subject) +
                        " is a robot (Robot" + std::to_string(subject) + " files exist)");
    }
  }

  // Time window.
  int64_t t0 = std::numeric_limits<int64_t>::max();
  for (const auto& r : ds.robots) {
    if (!r.odometry.empty()) t0 = std::min(t0, r.odometry.front().utime);
    if (!r.measurements.empty()) t0 = std::min(t0, r.measurements.front().utime);
    if (!r.groundtruth.empty()) t0 = std::min(t0, r.groundtruth.front().utime);
  }
  const int64_t lo = t0 + toUtime(options.start_offset_s);
  const int64_t hi = options.duration_s > 0 ? lo + toUtime(options.duration_s)
                                            : std::numeric_limits<int64_t>::max();
  auto keep = [&](auto& v) {
    v.erase(std::remove_if(v.begin(), v.end(),
                           [&](const auto& e) { return e.utime < lo || e.utime > hi; }),
            v.end());
  };
  ds.start_utime = std::numeric_limits<int64_t>::max();
  ds.end_utime = std::numeric_limits<int64_t>::min();
  for (auto& r : ds.robots) {
    keep(r.odometry);
    keep(r.measurements);
    keep(r.groundtruth);
    for (int64_t t : {r.odometry.empty() ? hi : r.odometry.front().utime,
                      r.groundtruth.empty() ? hi : r.groundtruth.front().utime}) {
      ds.start_utime = std::min(ds.start_utime, t);
    }
    for (int64_t t : {r.odometry.empty() ? lo : r.odometry.back().utime,
                      r.groundtruth.empty() ? lo : r.groundtruth.back().utime}) {
      ds.end_utime = std::max(ds.end_utime, t);
    }
  }
  return ds;
}

std::optional<Pose2> interpolateTrack(const std::vector<TimedPose>& track, int64_t utime,
                                      int64_t max_gap_us) {
  if (track.empty() || utime < track.front().utime || utime > track.back().utime) {
    return std::nullopt;
  }
  auto it = std::lower_bound(track.begin(), track.end(), utime,
                             [](const TimedPose& p, int64_t u) { return p.utime < u; });
  if (it->utime == utime) return it->pose;
  const TimedPose& b = *it;
  const TimedPose& a = *std::prev(it);
  if (b.utime - a.utime > max_gap_us) return std::nullopt;
  const double s = double(utime - a.utime) / double(b.utime - a.utime);
  return Pose2(a.pose.x + s * (b.pose.x - a.pose.x), a.pose.y + s * (b.pose.y - a.pose.y),
               a.pose.theta + s * common::angleDiff(b.pose.theta, a.pose.theta));
}

std::vector<TimedPose> integrateOdometry(const std::vector<MrclamOdometry>& odometry,
                                         const Pose2& start) {
  std::vector<TimedPose> out;
  out.reserve(odometry.size());
  Pose2 p = start;
  for (size_t k = 0; k < odometry.size(); ++k) {
    if (k > 0) {
      const auto& o = odometry[k - 1];
      const double dt = 1e-6 * double(odometry[k].utime - o.utime);
      const double dth = o.omega * dt;
      // Exact arc: chord length 2 (v/w) sin(dth/2) along the mean heading.
      const double chord =
          std::fabs(dth) > 1e-9 ? 2.0 * o.v / o.omega * std::sin(0.5 * dth) : o.v * dt;
      p = p.compose(Pose2(chord * std::cos(0.5 * dth), chord * std::sin(0.5 * dth), dth));
    }
    out.push_back({odometry[k].utime, p});
  }
  return out;
}

}  // namespace tether::datasets
