#include "session/radio_link.h"

#include <fstream>
#include <sstream>

namespace tether::session {

namespace {
std::string number(double v) {
  std::ostringstream os;
  os.precision(12);
  os << v;
  return os.str();
}
}  // namespace

relay::FaultParams readSessionFaults(const std::string& path) {
  relay::FaultParams defaults;
  defaults.channels = kRadioChannels;
  return relay::readFaultsFile(path, defaults);
}

std::vector<std::string> relayCommand(const std::string& relay_exe, const std::string& base_url,
                                      const std::string& explorer_url, const relay::FaultParams& p,
                                      double speed) {
  std::vector<std::string> args{relay_exe,
                                "--from",
                                base_url,
                                "--to",
                                explorer_url,
                                "--carry",
                                kRadioCarried,
                                "--loss",
                                number(p.loss),
                                "--delay-ms",
                                number(p.delay_ms),
                                "--jitter-ms",
                                number(p.jitter_ms),
                                "--duplicate",
                                number(p.duplicate),
                                "--reorder",
                                number(p.reorder),
                                "--seed",
                                std::to_string(p.seed),
                                "--channels",
                                p.channels};
  args.push_back("--time-scale");
  args.push_back(number(speed));
  if (p.outage.active()) {
    args.push_back("--burst-outage");
    args.push_back(relay::formatBurstOutage(p.outage));
  }
  return args;
}

std::vector<std::string> wiringCommand(const std::string& relay_exe, const std::string& base_url,
                                       const std::string& explorer_url, double speed) {
  return {relay_exe,
          "--from",
          base_url,
          "--to",
          explorer_url,
          "--carry",
          std::string("(") + kExplorerWiring + ")",
          "--loss",
          "0",
          "--seed",
          "1",
          "--time-scale",
          number(speed)};
}

std::optional<nlohmann::json> relayCounts(const std::string& relay_log) {
  std::ifstream in(relay_log);
  std::string line;
  std::optional<nlohmann::json> last;
  while (std::getline(in, line)) {
    if (line.empty() || line.front() != '{') continue;
    try {
      last = nlohmann::json::parse(line);
    } catch (const nlohmann::json::exception&) {
      // a torn line (the relay was killed while writing) is no count
    }
  }
  return last;
}

std::vector<std::string> floodCommand(const std::string& flood_exe, const std::string& url,
                                      double rate, unsigned seed) {
  return {flood_exe, "--lcm-url", url, "--rate", number(rate), "--seed", std::to_string(seed)};
}

nlohmann::json faultsJson(const std::string& file, const relay::FaultParams& p) {
  return {{"file", file},
          {"loss", p.loss},
          {"burst_outage", p.outage.active() ? relay::formatBurstOutage(p.outage) : ""},
          {"delay_ms", p.delay_ms},
          {"jitter_ms", p.jitter_ms},
          {"duplicate", p.duplicate},
          {"reorder", p.reorder},
          {"seed", p.seed},
          {"channels", p.channels}};
}

}  // namespace tether::session
