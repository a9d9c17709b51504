// The user's calibration workflow with the programs: tether-sim renders chessboard images of
// the realistic camera, tether-calibrate-camera estimates its calibration from the folder.
#include <catch2/catch.hpp>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "common/camera_calibration.h"

namespace fs = std::filesystem;

namespace {

const std::string kBin = std::string(TETHER_BINARY_DIR) + "/bin/";

int run(const std::string& command, const std::string& log) {
  return std::system((command + " > " + log + " 2>&1").c_str());
}

std::string read(const std::string& file) {
  std::ifstream in(file);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

}  // namespace

TEST_CASE("tether-sim renders chessboard images that tether-calibrate-camera calibrates from",
          "[calibration][multiprocess]") {
  const fs::path dir = fs::path(TETHER_BINARY_DIR) / "tests" / "calibration" / "workflow";
  fs::remove_all(dir);
  fs::create_directories(dir);
  // A world whose explorer camera has the realistic lens, as its file says.
  const std::string world = (dir / "lens.yaml").string();
  std::ofstream(world) << read(std::string(TETHER_SOURCE_DIR) + "/sim/worlds/tiny.yaml")
                       << "explorer_camera:\n"
                          "  distortion: {k1: -0.266, k2: -0.0386, p1: 0.00178, p2: -0.00028, "
                          "k3: 0.238}\n"
                          "  principal_point_offset_px: [11.4, -2.0]\n"
                          "  jpeg_quality: 75\n";
  const std::string boards = (dir / "boards").string();
  const std::string sim_log = (dir / "sim.log").string();
  REQUIRE(run(kBin + "tether-sim --world " + world + " --chessboard-images " + boards +
                  " --chessboard-views 12 --seed 3",
              sim_log) == 0);
  CHECK(fs::exists(fs::path(boards) / "board_011.png"));
  const auto truth = tether::common::loadCalibration(boards + "/simulated_truth.yaml");
  CHECK(truth.distortion[0] == Approx(-0.266));

  const std::string out = (dir / "camera.yaml").string();
  const std::string cal_log = (dir / "calibrate.log").string();
  INFO(read(cal_log));
  REQUIRE(run(kBin + "tether-calibrate-camera " + boards + " --out " + out + " --quiet", cal_log) ==
          0);
  const auto est = tether::common::loadCalibration(out);
  CHECK(est.width == 320);
  CHECK(est.views >= 10);
  CHECK(est.intrinsics.fx == Approx(truth.intrinsics.fx).epsilon(0.02));
  CHECK(est.distortion[0] == Approx(truth.distortion[0]).margin(0.05));
  CHECK(read(cal_log).find("RMS reprojection error") != std::string::npos);

  // A folder without boards, a scene the world lacks: errors that say so.
  CHECK(run(kBin + "tether-calibrate-camera " + (dir / "none").string() + " --out " + out,
            cal_log) != 0);
  CHECK(read(cal_log).find("is not a folder") != std::string::npos);
  CHECK(run(kBin + "tether-sim --world tiny --scene night --snapshot " + (dir / "snap").string(),
            sim_log) != 0);
  CHECK(read(sim_log).find("scene 'night'") != std::string::npos);
}
