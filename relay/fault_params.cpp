#include "relay/fault_params.h"

#include <cmath>
#include <regex>
#include <sstream>
#include <stdexcept>

#include "common/param_reader.h"

namespace tether::relay {

namespace {

double parseSeconds(const std::string& part, const std::string& whole) {
  std::size_t used = 0;
  double v = NAN;
  try {
    v = std::stod(part, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (part.empty() || used != part.size() || !std::isfinite(v) || v < 0.0) {
    throw std::invalid_argument("burst outage '" + whole +
                                "': expected S@T, seconds of outage at seconds after start "
                                "(non-negative numbers, e.g. 5@30)");
  }
  return v;
}

void checkProbability(const char* field, double p) {
  if (!(p >= 0.0 && p <= 1.0))
    throw std::invalid_argument(std::string(field) + " " + std::to_string(p) +
                                ": expected a probability in [0, 1]");
}

}  // namespace

BurstOutage parseBurstOutage(const std::string& text) {
  const auto at = text.find('@');
  if (at == std::string::npos) parseSeconds("", text);  // throws the common message
  BurstOutage o;
  o.duration_s = parseSeconds(text.substr(0, at), text);
  o.start_s = parseSeconds(text.substr(at + 1), text);
  return o;
}

std::string formatBurstOutage(const BurstOutage& o) {
  std::ostringstream os;
  os << o.duration_s << "@" << o.start_s;
  return os.str();
}

FaultParams onWallClock(const FaultParams& p, double time_scale) {
  if (!(time_scale > 0.0) || !std::isfinite(time_scale))
    throw std::invalid_argument("time scale " + std::to_string(time_scale) + ": expected > 0");
  FaultParams w = p;
  w.outage.duration_s /= time_scale;
  w.outage.start_s /= time_scale;
  w.delay_ms /= time_scale;
  w.jitter_ms /= time_scale;
  return w;
}

void validateFaultParams(const FaultParams& p) {
  checkProbability("loss", p.loss);
  checkProbability("duplicate", p.duplicate);
  checkProbability("reorder", p.reorder);
  if (!(p.delay_ms >= 0.0) || !std::isfinite(p.delay_ms))
    throw std::invalid_argument("delay_ms " + std::to_string(p.delay_ms) + ": expected >= 0");
  if (!(p.jitter_ms >= 0.0) || !std::isfinite(p.jitter_ms))
    throw std::invalid_argument("jitter_ms " + std::to_string(p.jitter_ms) + ": expected >= 0");
  try {
    std::regex re(p.channels);
  } catch (const std::regex_error& e) {
    throw std::invalid_argument("channels '" + p.channels + "': not a regular expression (" +
                                e.what() + ")");
  }
}

FaultParams readFaultsFile(const std::string& path, const FaultParams& defaults) {
  common::ParamReader r = common::ParamReader::fromFile(path);
  FaultParams p = defaults;
  r.read("loss", p.loss, 0.0, 1.0);
  r.read("delay_ms", p.delay_ms, 0.0, 1e6);
  r.read("jitter_ms", p.jitter_ms, 0.0, 1e6);
  r.read("duplicate", p.duplicate, 0.0, 1.0);
  r.read("reorder", p.reorder, 0.0, 1.0);
  int seed = static_cast<int>(p.seed);
  r.read("seed", seed, 0);
  p.seed = static_cast<uint64_t>(seed);
  r.read("channels", p.channels);
  std::string outage;
  r.read("burst_outage", outage);
  try {
    if (!outage.empty()) p.outage = parseBurstOutage(outage);
  } catch (const std::invalid_argument& e) {
    r.fail("burst_outage", e.what());
  }
  try {
    validateFaultParams(p);  // the ranges are read-checked; what is left is the regex
  } catch (const std::invalid_argument& e) {
    r.fail("channels", e.what());
  }
  r.finish();
  return p;
}

}  // namespace tether::relay
