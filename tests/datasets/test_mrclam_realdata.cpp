// The MRCLAM reader and evaluation on the real Dataset7 files (label realdata).
#include <catch2/catch.hpp>
#include <cstdlib>
#include <filesystem>
#include <lcm/lcm-cpp.hpp>
#include <map>

#include "datasets/mrclam_dataset.h"
#include "datasets/mrclam_evaluation.h"
#include "tests/shared_data.h"

using namespace tether;

namespace {
const char* kDataset = "mrclam/Dataset7";
std::string datasetDir() { return testing::sharedDataDir() + "/" + kDataset; }
}  // namespace

TEST_CASE("MRCLAM Dataset7 parses with the documented row counts", "[mrclam][realdata]") {
  if (!testing::requireSharedData(kDataset)) return;
  const auto ds = datasets::loadMrclam(datasetDir());
  REQUIRE(ds.numRobots() == 5);
  CHECK(ds.landmarks.size() == 15);
  CHECK(ds.barcode_to_subject.size() == 20);
  // Data rows (file lines minus the 4 header lines), counted independently with grep.
  const size_t odo[5] = {58598, 60936, 55085, 62207, 59787};
  const size_t gt[5] = {58389, 56529, 53545, 63081, 58414};
  const size_t meas[5] = {3228, 4518, 5399, 2377, 4760};
  for (int i = 0; i < 5; ++i) {
    CHECK(ds.robots[i].odometry.size() == odo[i]);
    CHECK(ds.robots[i].groundtruth.size() == gt[i]);
    CHECK(ds.robots[i].measurements.size() + ds.robots[i].misreads == meas[i]);
  }
  // The misreads: barcodes 34 (once) and 52 (8 times), all by Robot3.
  CHECK(ds.robots[2].misreads == 9);
  CHECK(ds.misreads() == 9);
  // Barcode mapping: robot 1 is barcode 5, landmark 6 is barcode 63, landmark 20 barcode 25.
  CHECK(ds.barcode_to_subject.at(5) == 1);
  CHECK(ds.barcode_to_subject.at(63) == 6);
  CHECK(ds.barcode_to_subject.at(25) == 20);
  const auto& m0 = ds.robots[0].measurements.front();  // "1248446189.249  61  1.682  0.032"
  CHECK(m0.utime == 1248446189249000LL);
  CHECK(m0.barcode == 61);
  CHECK(m0.subject == 14);
  CHECK(m0.range == Approx(1.682));
  CHECK(ds.landmarks.at(6).position.x() == Approx(0.58842660));
  std::map<int, int> per_subject;
  for (const auto& r : ds.robots) {
    for (const auto& m : r.measurements) {
      ++per_subject[m.subject];
      REQUIRE(m.subject >= 1);
      REQUIRE(m.subject <= 20);
    }
  }
  CHECK(per_subject.size() == 20);
}

TEST_CASE("MRCLAM evaluation on a 120 s slice is within bounds", "[mrclam][realdata]") {
  if (!testing::requireSharedData(kDataset)) return;
  datasets::MrclamLoadOptions lo;
  lo.duration_s = 120.0;
  const auto ds = datasets::loadMrclam(datasetDir(), lo);
  const auto r = datasets::evaluateMrclam(ds);
  // The robots start 8.6 s after the first ground truth and the slice ends with the first robot's
  // odometry: about 111 s are evaluated.
  CHECK(r.duration_s > 100.0);
  CHECK(r.duration_s < 120.0);
  // Noise estimates: the camera's range error grows with range, the bearing is good to ~1 deg.
  CHECK(r.measurement.range_sigma_per_m > 0.01);
  CHECK(r.measurement.range_sigma_per_m < 0.06);
  CHECK(r.measurement.bearing_sigma_rad > 0.005);
  CHECK(r.measurement.bearing_sigma_rad < 0.02);
  double odo = 0, tether = 0, lm = 0, coop = 0;
  for (const auto& rr : r.robots) {
    INFO(rr.name);
    // Bounds: in 111 s the odometry of four robots drifts only ~0.25 m, so "beating odometry by
    // a wide margin" is a full-run target (tether-bench mrclam). Here: the landmark and
    // cooperative filters stay within about twice the accuracy one range-bearing fix allows at
    // 2-3 m (sigma_r ~ 0.1 m), the cooperative filter beats odometry on every robot, and
    // everything beats odometry on average.
    CHECK(rr.landmark.position_rmse_m < 0.25);
    CHECK(rr.cooperative.position_rmse_m < 0.2);
    CHECK(rr.cooperative.position_rmse_m < rr.odometry.position_rmse_m);
    CHECK(rr.tether_mean.position_rmse_m < 0.35);
    // Consistency: a mean NEES far above 3 would mean a covariance much too small.
    CHECK(rr.cooperative.mean_nees > 1.0);
    CHECK(rr.cooperative.mean_nees < 10.0);
    CHECK(rr.landmark.mean_nees < 10.0);
    CHECK(rr.landmark.counts.accepted > 100);
    odo += rr.odometry.position_rmse_m / 5;
    tether += rr.tether_mean.position_rmse_m / 5;
    lm += rr.landmark.position_rmse_m / 5;
    coop += rr.cooperative.position_rmse_m / 5;
  }
  CHECK(odo > 0.3);  // Robot1's odometry alone drifts more than 1 m in this slice
  CHECK(tether < 0.8 * odo);
  CHECK(lm < 0.6 * odo);
  CHECK(coop < 0.4 * odo);
  CHECK(r.trajectory.size() > 1000);
}

TEST_CASE("tether-mrclam to-lcm writes a time-ordered log of a slice of the real data",
          "[mrclam][realdata]") {
  if (!testing::requireSharedData(kDataset)) return;
  const std::string out = std::string(TETHER_BINARY_DIR) + "/test_mrclam_tmp/mrclam.lcmlog";
  std::filesystem::create_directories(std::string(TETHER_BINARY_DIR) + "/test_mrclam_tmp");
  const std::string cmd = std::string(TETHER_BINARY_DIR) + "/bin/tether-mrclam to-lcm " +
                          datasetDir() + " " + out + " 2>/dev/null";
  REQUIRE(std::system(cmd.c_str()) == 0);
  lcm::LogFile log(out, "r");
  REQUIRE(log.good());
  std::map<std::string, int> counts;
  int64_t last = 0;
  bool ordered = true;
  for (const lcm::LogEvent* e = log.readNextEvent(); e; e = log.readNextEvent()) {
    ++counts[e->channel];
    ordered = ordered && e->timestamp >= last;
    last = e->timestamp;
  }
  CHECK(ordered);
  CHECK(counts["ROBOT1_ODOM"] == 58598);
  CHECK(counts["ROBOT3_MEASUREMENT"] == 5399 - 9);
  CHECK(counts["TRUTH"] > 50000);
}
