#include "common/status_message.h"

#include "common/lcm_node.h"

namespace tether::common {

tether::status_t makeStatus(int64_t utime, const std::string& process, const std::string& state,
                            const std::string& detail, int done, int total,
                            const std::map<std::string, int64_t>& counters) {
  tether::status_t s;
  s.utime = utime;
  s.process = process;
  s.state = state;
  s.detail = detail;
  s.done = done;
  s.total = total;
  for (const auto& [k, v] : counters) {
    s.counter_names.push_back(k);
    s.counter_values.push_back(v);
  }
  s.num_counters = static_cast<int32_t>(s.counter_names.size());
  return s;
}

std::map<std::string, int64_t> rejectCounters(const LcmNode& node) {
  std::map<std::string, int64_t> out;
  const std::string& prefix = node.prefix();
  auto add = [&](const char* reason, const std::map<std::string, int64_t>& by_channel) {
    for (const auto& [ch, n] : by_channel) {
      const bool prefixed = !prefix.empty() && ch.rfind(prefix, 0) == 0;
      out[std::string(kRejectedCounter) + reason + "." +
          (prefixed ? ch.substr(prefix.size()) : ch)] = n;
    }
  };
  add("undecodable", node.decodeErrors());
  add("invalid", node.invalidMessages());
  add("unauthenticated", node.unauthenticated());
  return out;
}

std::optional<std::pair<std::string, std::string>> parseRejectCounter(const std::string& name) {
  const std::string head = kRejectedCounter;
  if (name.rfind(head, 0) != 0) return std::nullopt;
  const size_t dot = name.find('.', head.size());
  if (dot == std::string::npos || dot == head.size() || dot + 1 == name.size()) return std::nullopt;
  return std::make_pair(name.substr(head.size(), dot - head.size()), name.substr(dot + 1));
}

}  // namespace tether::common
