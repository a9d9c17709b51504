// The MRCLAM reader on small synthetic files: errors name the file and line; misreads are
// counted; the time slice and the odometry integration.
#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>

#include "common/angle.h"
#include "datasets/mrclam_dataset.h"

using namespace tether;
namespace fs = std::filesystem;

namespace {

const char* kHeader = "# a\n# b\n# c\n# d\n";

fs::path makeDataset(const std::string& name) {
  const fs::path dir = fs::path(TETHER_BINARY_DIR) / "test_mrclam_tmp" / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  std::ofstream(dir / "Barcodes.dat") << kHeader << " 1\t5\n 2\t14\n 3\t63\n";
  std::ofstream(dir / "Landmark_Groundtruth.dat") << kHeader << " 3\t1.0\t2.0\t0.001\t0.002\n";
  for (int r = 1; r <= 2; ++r) {
    const std::string n = "Robot" + std::to_string(r);
    std::ofstream(dir / (n + "_Odometry.dat"))
        << kHeader << "100.000\t0.1\t0.0\n100.500\t0.1\t0.5\n101.000\t0.0\t0.0\n";
    std::ofstream(dir / (n + "_Groundtruth.dat"))
        << kHeader << "99.990\t0.0\t0.0\t0.0\n100.990\t1.0\t0.0\t0.2\n";
    std::ofstream(dir / (n + "_Measurement.dat"))
        << kHeader << "100.100\t63\t1.5\t0.1\n100.200\t99\t2.0\t0.0\n100.300\t" << (r == 1 ? 14 : 5)
        << "\t3.0\t-0.2\n";
  }
  return dir;
}

}  // namespace

TEST_CASE("MRCLAM reader maps barcodes, counts misreads and slices time", "[mrclam]") {
  const fs::path dir = makeDataset("good");
  const auto ds = datasets::loadMrclam(dir.string());
  REQUIRE(ds.numRobots() == 2);
  CHECK(ds.robots[0].odometry.size() == 3);
  REQUIRE(ds.robots[0].measurements.size() == 2);
  CHECK(ds.robots[0].misreads == 1);  // barcode 99 is in no table
  CHECK(ds.misreads() == 2);
  CHECK(ds.robots[0].measurements[0].subject == 3);
  CHECK(ds.robots[0].measurements[1].subject == 2);
  CHECK(ds.robots[1].measurements[1].subject == 1);
  CHECK(ds.isRobot(2));
  CHECK_FALSE(ds.isRobot(3));
  CHECK(ds.landmarks.at(3).position.y() == Approx(2.0));
  CHECK(ds.robots[0].odometry[1].utime == 100500000);
  CHECK(ds.start_utime == 99990000);

  datasets::MrclamLoadOptions lo;
  lo.start_offset_s = 0.1;
  lo.duration_s = 0.5;  // [100.09, 100.59]
  const auto sl = datasets::loadMrclam(dir.string(), lo);
  CHECK(sl.robots[0].odometry.size() == 1);
  CHECK(sl.robots[0].measurements.size() == 2);
  CHECK(sl.robots[0].groundtruth.empty());
}

TEST_CASE("MRCLAM odometry integration and track interpolation", "[mrclam]") {
  std::vector<datasets::MrclamOdometry> o{{0, 0.2, 0.0}, {1000000, 0.1, 0.5}, {2000000, 0.0, 0.0}};
  const auto p = datasets::integrateOdometry(o, common::Pose2(1.0, 0.0, 0.0));
  REQUIRE(p.size() == 3);
  CHECK(p[1].pose.x == Approx(1.2));
  // An arc of radius 0.2 m through 0.5 rad.
  CHECK(p[2].pose.x == Approx(1.2 + 0.2 * std::sin(0.5)));
  CHECK(p[2].pose.y == Approx(0.2 * (1.0 - std::cos(0.5))));
  CHECK(p[2].pose.theta == Approx(0.5));

  std::vector<datasets::TimedPose> track{
      {0, {0, 0, 3.0}}, {100000, {1, 2, -3.0}}, {1000000, {5, 5, 0}}};
  const auto mid = datasets::interpolateTrack(track, 50000);
  REQUIRE(mid);
  CHECK(mid->x == Approx(0.5));
  CHECK(std::fabs(mid->theta) == Approx(common::kPi).margin(1e-9));  // the short way round
  CHECK_FALSE(datasets::interpolateTrack(track, 500000));            // across a 0.9 s gap
  CHECK_FALSE(datasets::interpolateTrack(track, 2000000));
}

TEST_CASE("a missing MRCLAM file gives an error naming it", "[mrclam]") {
  const fs::path dir = makeDataset("missing");
  fs::remove(dir / "Robot2_Measurement.dat");
  try {
    datasets::loadMrclam(dir.string());
    FAIL("no error");
  } catch (const datasets::MrclamError& e) {
    CHECK_THAT(e.what(), Catch::Contains("Robot2_Measurement.dat"));
    CHECK_THAT(e.what(), Catch::Contains("cannot open"));
  }
  fs::remove(dir / "Barcodes.dat");
  CHECK_THROWS_WITH(datasets::loadMrclam(dir.string()), Catch::Contains("Barcodes.dat"));
  CHECK_THROWS_WITH(datasets::loadMrclam((dir / "nope").string()),
                    Catch::Contains("not a directory"));
}

TEST_CASE("malformed MRCLAM lines give errors naming file and line", "[mrclam]") {
  const fs::path dir = makeDataset("bad");
  std::ofstream(dir / "Robot1_Odometry.dat") << kHeader << "100.0\t0.1\t0.0\n100.5\t0.1\n";
  CHECK_THROWS_WITH(datasets::loadMrclam(dir.string()),
                    Catch::Contains("Robot1_Odometry.dat:6") && Catch::Contains("3 columns"));
  std::ofstream(dir / "Robot1_Odometry.dat") << kHeader << "100.0\t0.1\t0.0\n100.5\tx\t0.0\n";
  CHECK_THROWS_WITH(datasets::loadMrclam(dir.string()),
                    Catch::Contains("Robot1_Odometry.dat:6") && Catch::Contains("'x'"));
  std::ofstream(dir / "Robot1_Odometry.dat") << kHeader << "100.0\t0.1\t0.0\n99.5\t0.1\t0.0\n";
  CHECK_THROWS_WITH(datasets::loadMrclam(dir.string()),
                    Catch::Contains("Robot1_Odometry.dat:6") && Catch::Contains("backwards"));
  std::ofstream(dir / "Robot1_Odometry.dat") << kHeader << "100.0\t0.1\t0.0\n";
  std::ofstream(dir / "Robot1_Measurement.dat") << kHeader << "100.0\t6.5\t1.0\t0.0\n";
  CHECK_THROWS_WITH(datasets::loadMrclam(dir.string()),
                    Catch::Contains("Robot1_Measurement.dat:5") && Catch::Contains("integer"));
}
