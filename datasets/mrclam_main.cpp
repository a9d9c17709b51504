// tether-mrclam: tools for the UTIAS MRCLAM dataset.
//   tether-mrclam to-lcm DATASET_DIR OUT.lcmlog   the dataset as an LCM log in time order
//   tether-mrclam eval DATASET_DIR [--out DIR]     localisation RMSE/NEES table, JSON and plot
#include <CLI/CLI.hpp>
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <lcm/lcm-cpp.hpp>
#include <map>
#include <vector>

#include "common/lcm_convert.h"
#include "datasets/mrclam_dataset.h"
#include "datasets/mrclam_evaluation.h"
#include "datasets/mrclam_json.h"
#include "datasets/mrclam_report.h"
#include "tether/odometry_t.hpp"
#include "tether/range_bearing_t.hpp"
#include "tether/truth_t.hpp"

namespace {

using namespace tether;
using namespace tether::datasets;

std::string upper(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return std::toupper(c); });
  return s;
}

struct Event {
  int64_t utime;
  int order;  // ties: truth, odometry, measurements
  std::string channel;
  std::vector<uint8_t> data;
};

template <typename M>
Event encode(int64_t utime, int order, const std::string& channel, M& msg) {
  Event e{utime, order, channel, std::vector<uint8_t>(msg.getEncodedSize())};
  msg.encode(e.data.data(), 0, static_cast<int>(e.data.size()));
  return e;
}

int toLcm(const std::string& dir, const std::string& out, const std::string& prefix,
          double wheel_base) {
  const MrclamDataset ds = loadMrclam(dir);
  std::vector<Event> events;
  for (const auto& r : ds.robots) {
    const std::string ch = prefix + upper(r.name);
    // Odometry poses: dead reckoning in the odometry frame whose origin is the robot's start pose.
    const auto poses = integrateOdometry(r.odometry, common::Pose2());
    double distance = 0.0;
    for (size_t k = 0; k < poses.size(); ++k) {
      odometry_t m;
      m.utime = poses[k].utime;
      m.pose = common::toLcm(poses[k].pose);
      const double dt = k > 0 ? 1e-6 * double(r.odometry[k].utime - r.odometry[k - 1].utime) : 0;
      const double v = k > 0 ? r.odometry[k - 1].v : 0.0, w = k > 0 ? r.odometry[k - 1].omega : 0;
      m.d_left = (v - 0.5 * wheel_base * w) * dt;
      m.d_right = (v + 0.5 * wheel_base * w) * dt;
      m.v = r.odometry[k].v;
      m.omega = r.odometry[k].omega;
      distance += std::fabs(v * dt);
      m.distance = distance;
      events.push_back(encode(m.utime, 1, ch + "_ODOM", m));
    }
    for (const auto& z : r.measurements) {
      range_bearing_t m;
      m.utime = z.utime;
      m.observer = r.name;
      m.subject = z.subject;
      m.subject_is_robot = ds.isRobot(z.subject);
      m.range = z.range;
      m.bearing = z.bearing;
      events.push_back(encode(m.utime, 2, ch + "_MEASUREMENT", m));
    }
  }
  // TRUTH: one message per ground-truth time stamp with every robot seen at that time.
  std::map<int64_t, std::vector<std::pair<std::string, common::Pose2>>> truth;
  for (const auto& r : ds.robots) {
    for (const auto& g : r.groundtruth) truth[g.utime].push_back({r.name, g.pose});
  }
  for (auto& [t, list] : truth) {
    truth_t m;
    m.utime = t;
    m.num_robots = static_cast<int32_t>(list.size());
    for (const auto& [name, pose] : list) {
      m.names.push_back(name);
      m.poses.push_back(common::toLcm(pose));
    }
    events.push_back(encode(t, 0, prefix + "TRUTH", m));
  }
  std::stable_sort(events.begin(), events.end(), [](const Event& a, const Event& b) {
    return a.utime != b.utime ? a.utime < b.utime : a.order < b.order;
  });
  lcm::LogFile log(out, "w");
  if (!log.good()) throw std::runtime_error(out + ": cannot open for writing");
  for (auto& e : events) {
    lcm::LogEvent le;
    le.eventnum = 0;
    le.timestamp = e.utime;
    le.channel = e.channel;
    le.datalen = static_cast<int32_t>(e.data.size());
    le.data = e.data.data();
    if (log.writeEvent(&le) != 0) throw std::runtime_error(out + ": write failed");
  }
  std::cerr << "tether-mrclam: wrote " << events.size() << " events (" << ds.numRobots()
            << " robots, " << ds.numMeasurements() << " measurements, " << ds.misreads()
            << " misreads dropped, " << truth.size() << " TRUTH) to " << out << "\n";
  return 0;
}

int eval(const std::string& dir, const std::string& out_dir, const MrclamLoadOptions& lo,
         MrclamEvalParams params) {
  const MrclamDataset ds = loadMrclam(dir, lo);
  std::cerr << "tether-mrclam: " << ds.numRobots() << " robots, " << ds.numMeasurements()
            << " measurements (" << ds.misreads() << " misreads dropped); evaluating...\n";
  const MrclamEvalResult r = evaluateMrclam(ds, params);
  const std::string md = markdownReport(r);
  std::cout << md;
  if (!out_dir.empty()) {
    std::filesystem::create_directories(out_dir);
    std::ofstream(std::filesystem::path(out_dir) / "mrclam_eval.md") << md;
    std::ofstream(std::filesystem::path(out_dir) / "mrclam_eval.json")
        << evaluationJson(r).dump(2) << "\n";
    const std::string png = plotTrajectories(r, out_dir);
    std::cerr << "tether-mrclam: wrote " << out_dir << "/mrclam_eval.{md,json} and " << png << "\n";
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "tether-mrclam: the UTIAS MRCLAM dataset as an LCM log, and localisation "
      "experiments on it (odometry, virtual tether, landmarks, cooperative EKF)"};
  app.require_subcommand(1);
  std::string dir, out, prefix, out_dir;
  double wheel_base = 0.26;
  auto* tolcm = app.add_subcommand("to-lcm",
                                   "Write the dataset as an LCM log in time order: "
                                   "odometry_t on ROBOTn_ODOM, range_bearing_t on "
                                   "ROBOTn_MEASUREMENT, truth_t on TRUTH");
  tolcm->add_option("dataset", dir, "MRCLAM dataset directory")->required();
  tolcm->add_option("out", out, "Output LCM log file")->required();
  tolcm->add_option("--prefix", prefix, "Channel prefix");
  tolcm->add_option("--wheel-base", wheel_base,
                    "m, wheel separation used to fill d_left/d_right (iRobot Create: 0.26)");
  auto* ev = app.add_subcommand("eval", "Position/heading RMSE and NEES of each method per robot");
  MrclamLoadOptions lo;
  MrclamEvalParams params;
  ev->add_option("dataset", dir, "MRCLAM dataset directory")->required();
  ev->add_option("--out", out_dir, "Write mrclam_eval.md, mrclam_eval.json and a PNG plot here");
  ev->add_option("--start", lo.start_offset_s, "s, start offset into the dataset");
  ev->add_option("--duration", lo.duration_s, "s, length of the slice (0: to the end)");
  ev->add_option("--gate", params.gate_probability,
                 "chi-square gate probability (<= 0 disables gating)");
  ev->add_option("--plot-robot", params.plot_robot, "robot index (0-based) to plot");
  CLI11_PARSE(app, argc, argv);
  try {
    if (*tolcm) return toLcm(dir, out, prefix, wheel_base);
    return eval(dir, out_dir, lo, params);
  } catch (const std::exception& e) {
    std::cerr << "tether-mrclam: " << e.what() << "\n";
    return 1;
  }
}
