#include "logtool/log_copy.h"

#include <filesystem>
#include <map>
#include <optional>
#include <regex>
#include <stdexcept>

#include "common/lcm_log_reader.h"

namespace tether::logtool {

namespace fs = std::filesystem;

CopyResult copyLog(const std::string& in, const std::string& out, const EventFilter& keep,
                   const ProgressFn& progress) {
  std::error_code ec;
  if (fs::exists(out) && fs::equivalent(in, out, ec))
    throw std::runtime_error("output log '" + out + "' is the input log");
  common::LcmLogReader reader(in);
  lcm::LogFile writer(out, "w");
  if (!writer.good()) throw std::runtime_error("cannot write LCM log '" + out + "'");
  CopyResult r;
  while (const lcm::LogEvent* ev = reader.next()) {
    ++r.read;
    if (keep(*ev)) {
      lcm::LogEvent copy = *ev;  // the writer numbers the events itself
      if (writer.writeEvent(&copy) != 0)
        throw std::runtime_error("cannot write LCM log '" + out + "' (disk full?)");
      ++r.written;
    }
    if (r.read % 4096 == 0 && progress) progress(reader.position(), reader.size());
  }
  if (progress) progress(reader.size(), reader.size());
  r.damaged_regions = reader.damagedRegions();
  return r;
}

CopyResult cutLog(const std::string& in, const std::string& out, double from_s, double to_s,
                  const ProgressFn& progress) {
  if (!(from_s >= 0.0) || !(to_s > from_s)) {
    throw std::invalid_argument("cut: need 0 <= --from < --to, got " + std::to_string(from_s) +
                                " and " + std::to_string(to_s));
  }
  std::optional<int64_t> start;
  return copyLog(
      in, out,
      [&](const lcm::LogEvent& ev) {
        if (!start) start = ev.timestamp;
        const double t = 1e-6 * static_cast<double>(ev.timestamp - *start);
        return t >= from_s && t < to_s;
      },
      progress);
}

CopyResult filterLog(const std::string& in, const std::string& out, const std::string& regex,
                     const ProgressFn& progress) {
  std::regex re;
  try {
    re = std::regex(regex);
  } catch (const std::regex_error& e) {
    throw std::invalid_argument("filter: '" + regex + "' is no regular expression: " + e.what());
  }
  std::map<std::string, bool> matched;  // a log has few channels and many events
  return copyLog(
      in, out,
      [&](const lcm::LogEvent& ev) {
        auto it = matched.find(ev.channel);
        if (it == matched.end())
          it = matched.emplace(ev.channel, std::regex_match(ev.channel, re)).first;
        return it->second;
      },
      progress);
}

}  // namespace tether::logtool
