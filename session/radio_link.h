#pragma once
// tether-session --faults: the radio link between the robots' bus and the simulator's, a
// tether-relay child with the faults of a FILE.yaml, and what it did (its JSON line of counts
// at exit, read back from its log for summary.json). --flood: a tether-flood child.

#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "relay/fault_params.h"

namespace tether::session {

// Channels that suffer the faults when the file names none: all but the ground truth, which
// belongs to evaluation and does not travel on the robots' radio.
constexpr const char* kRadioChannels = "(?!TRUTH$).*";

// The faults of FILE.yaml (relay/fault_params.h), channels kRadioChannels unless it names
// them. Throws common::ParamError naming the file, key and value.
relay::FaultParams readSessionFaults(const std::string& path);

// The relay's command line between the robots' bus (A) and the simulator's (B); the faults'
// times are simulated seconds of a simulation at `speed`.
std::vector<std::string> relayCommand(const std::string& relay_exe, const std::string& robots_url,
                                      const std::string& sim_url, const relay::FaultParams& p,
                                      double speed);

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
