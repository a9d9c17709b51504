#pragma once
// The STATUS heartbeat every process publishes (status_t), built in one place, and the one way
// every process reports in it the messages it rejected.

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <utility>

#include "tether/status_t.hpp"

namespace tether::common {

class LcmNode;

tether::status_t makeStatus(int64_t utime, const std::string& process, const std::string& state,
                            const std::string& detail, int done, int total,
                            const std::map<std::string, int64_t>& counters);

// Prefix of the counters of rejected messages: "rejected.REASON.CHANNEL".
constexpr const char* kRejectedCounter = "rejected.";

// What `node` rejected, by reason (undecodable, invalid, unauthenticated) and channel (without
// the node's prefix), as STATUS counters "rejected.REASON.CHANNEL". Every process that
// subscribes adds these to its STATUS; tether-session gathers them in summary.json.
std::map<std::string, int64_t> rejectCounters(const LcmNode& node);
// {reason, channel} of a counter name made by rejectCounters; nothing for another counter.
std::optional<std::pair<std::string, std::string>> parseRejectCounter(const std::string& name);

}  // namespace tether::common
