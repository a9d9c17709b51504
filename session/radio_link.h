#pragma once
// tether-session --faults: the radio link between the robots. The base (with the simulator of
// its drivers, the logger and the launcher) is on one bus, the explorer on another; the
// explorer's own drivers reach it over a faultless wire (a tether-relay carrying only their
// channels), everything the robots say to each other over the radio (a tether-relay with the
// faults of a FILE.yaml). What the radio did: its JSON line of counts at exit, read back from
// its log for summary.json. --flood: a tether-flood child.

#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "relay/fault_params.h"

namespace tether::session {

// What the wire between the explorer and its drivers carries: its camera, wheels and commands,
// and the simulator's ground truth (evaluation, no radio traffic).
constexpr const char* kExplorerWiring =
    "EXPLORER_CAMERA|EXPLORER_ODOM|EXPLORER_CMD|CAMERA_REQUEST|TRUTH";
// What the radio carries: every channel but the wired ones and the base's own drivers, which
// stay on the base's bus.
constexpr const char* kRadioCarried =
    "(?!(EXPLORER_CAMERA|EXPLORER_ODOM|EXPLORER_CMD|CAMERA_REQUEST|TRUTH|BASE_LASER|BASE_ODOM|"
    "BASE_CMD|BASE_CAMERA)$).*";
// Channels of the radio that suffer the faults when the file names none: all it carries.
constexpr const char* kRadioChannels = ".*";

// The faults of FILE.yaml (relay/fault_params.h), channels kRadioChannels unless it names
// them. Throws common::ParamError naming the file, key and value.
relay::FaultParams readSessionFaults(const std::string& path);

// The radio's command line between the base's bus (A) and the explorer's (B); the faults'
// times are simulated seconds of a simulation at `speed`.
std::vector<std::string> relayCommand(const std::string& relay_exe, const std::string& base_url,
                                      const std::string& explorer_url, const relay::FaultParams& p,
                                      double speed);
// The wire's: kExplorerWiring between the same buses, without faults.
std::vector<std::string> wiringCommand(const std::string& relay_exe, const std::string& base_url,
                                       const std::string& explorer_url, double speed);

// The last JSON object line of the relay's log (its counts at exit); nothing if there is none.
// The same for tether-flood's log.
std::optional<nlohmann::json> relayCounts(const std::string& relay_log);

// tether-session --flood RATE: a hostile host on the robots' bus for the whole run,
// tether-flood on every channel at RATE messages per second (relay/README.md).
std::vector<std::string> floodCommand(const std::string& flood_exe, const std::string& url,
                                      double rate, unsigned seed);

// The faults as summary.json records them.
nlohmann::json faultsJson(const std::string& file, const relay::FaultParams& p);

}  // namespace tether::session
