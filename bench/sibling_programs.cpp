#include "bench/sibling_programs.h"

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <stdexcept>

namespace tether::bench {

std::string programDir() {
  std::error_code ec;
  const std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  return ec ? std::string(".") : exe.parent_path().string();
}

double runProgram(const std::string& command, const std::string& what) {
  std::cerr << "bench: " << command << "\n";
  const auto t0 = std::chrono::steady_clock::now();
  const int rc = std::system((command + " 1>&2").c_str());
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (rc != 0) throw std::runtime_error(what + " failed (status " + std::to_string(rc) + ")");
  return wall;
}

nlohmann::json readProgramJson(const std::string& file) {
  std::ifstream in(file);
  if (!in) throw std::runtime_error("no " + file);
  return nlohmann::json::parse(in);
}

std::string calibrateExplorerCamera(const std::string& dir, const std::string& world,
                                    unsigned seed) {
  const std::filesystem::path cal(dir);
  const std::string bin = programDir();
  runProgram(bin + "/tether-sim --world " + world + " --seed " + std::to_string(seed) +
                 " --chessboard-images '" + (cal / "images").string() + "'",
             "tether-sim (chessboard images)");
  runProgram(bin + "/tether-calibrate-camera '" + (cal / "images").string() + "' --quiet --out '" +
                 (cal / "camera.yaml").string() + "'",
             "tether-calibrate-camera");
  return " --calibration '" + (cal / "camera.yaml").string() + "'";
}

}  // namespace tether::bench
