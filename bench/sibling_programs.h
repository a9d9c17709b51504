#pragma once
// Suites that run tether's programs (tether-session, tether-learn, tether-experiment) as
// subprocesses: found beside tether-bench, their output on stderr.

#include <nlohmann/json.hpp>
#include <string>

namespace tether::bench {

// The directory of the running tether-bench (its programs are built there).
std::string programDir();

// Runs `command` through the shell with stdout sent to stderr (the suite's JSON owns stdout);
// returns the wall seconds it took. Throws std::runtime_error naming `what` on a non-zero exit.
double runProgram(const std::string& command, const std::string& what);

// The JSON a program wrote into `file`; throws std::runtime_error naming the file when it is
// missing (and nlohmann's parse error when it is no JSON).
nlohmann::json readProgramJson(const std::string& file);

// The explorer camera of `world` calibrated as a user would, into DIR: chessboard images through
// the simulated camera, tether-calibrate-camera. Returns tether-learn's option for it
// (" --calibration 'DIR/camera.yaml'"). Throws as runProgram.
std::string calibrateExplorerCamera(const std::string& dir, const std::string& world,
                                    unsigned seed);

}  // namespace tether::bench
