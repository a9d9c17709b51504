#include "logtool/log_summary.h"

#include <algorithm>
#include <cstdio>
#include <ctime>
#include <sstream>

#include "common/lcm_log_reader.h"
#include "logtool/message_fingerprints.h"

namespace tether::logtool {

namespace {

// What an event takes in the file beside its channel name and message: sync word, event
// number, time stamp, channel and data lengths.
constexpr int64_t kEventHeaderBytes = 4 + 8 + 8 + 4 + 4;

std::string megabytes(double bytes) {
  char b[32];
  if (bytes < 1e6)
    std::snprintf(b, sizeof b, "%.1f kB", bytes / 1e3);
  else
    std::snprintf(b, sizeof b, "%.1f MB", bytes / 1e6);
  return b;
}

// Event times of lcm-logger are the Unix time of reception; show them as UTC.
std::string utcTime(int64_t utime) {
  const std::time_t t = static_cast<std::time_t>(utime / 1000000);
  std::tm tm{};
  if (!gmtime_r(&t, &tm)) return std::to_string(utime) + " us";
  char b[40];
  std::strftime(b, sizeof b, "%Y-%m-%d %H:%M:%S UTC", &tm);
  return b;
}

std::string typeList(const ChannelSummary& c) {
  std::string out;
  for (const auto& [name, n] : c.types) {
    if (!out.empty()) out += ", ";
    out += name;
    if (c.types.size() > 1) out += " (" + std::to_string(n) + ")";
  }
  return out;
}

}  // namespace

double ChannelSummary::rateHz() const {
  if (events < 2 || last_utime <= first_utime) return 0.0;
  return 1e6 * static_cast<double>(events - 1) / static_cast<double>(last_utime - first_utime);
}

LogSummary summarizeLog(const std::string& path, const ProgressFn& progress) {
  common::LcmLogReader log(path);
  LogSummary s;
  s.path = path;
  s.file_bytes = log.size();
  std::map<std::string, ChannelSummary> by_name;
  int64_t n = 0;
  while (const lcm::LogEvent* ev = log.next()) {
    ChannelSummary& c = by_name[ev->channel];
    if (c.events == 0) {
      c.name = ev->channel;
      c.first_utime = ev->timestamp;
    }
    ++c.events;
    c.bytes += kEventHeaderBytes + static_cast<int64_t>(ev->channel.size()) + ev->datalen;
    c.last_utime = std::max(c.last_utime, ev->timestamp);
    c.first_utime = std::min(c.first_utime, ev->timestamp);
    ++c.types[describeType(static_cast<const uint8_t*>(ev->data), ev->datalen)];
    s.first_utime = n == 0 ? ev->timestamp : std::min(s.first_utime, ev->timestamp);
    s.last_utime = std::max(s.last_utime, ev->timestamp);
    if (++n % 4096 == 0 && progress) progress(log.position(), log.size());
  }
  if (progress) progress(log.size(), log.size());
  s.events = n;
  s.damaged_regions = log.damagedRegions();
  for (auto& [name, c] : by_name) s.channels.push_back(std::move(c));
  return s;
}

nlohmann::json summaryJson(const LogSummary& s) {
  nlohmann::json channels = nlohmann::json::array();
  for (const auto& c : s.channels) {
    channels.push_back({{"name", c.name},
                        {"events", c.events},
                        {"bytes", c.bytes},
                        {"rate_hz", c.rateHz()},
                        {"first_utime", c.first_utime},
                        {"last_utime", c.last_utime},
                        {"types", c.types}});
  }
  return {{"path", s.path},
          {"file_bytes", s.file_bytes},
          {"events", s.events},
          {"first_utime", s.first_utime},
          {"last_utime", s.last_utime},
          {"duration_s", s.durationS()},
          {"damaged_regions", s.damaged_regions},
          {"channels", channels}};
}

std::string summaryText(const LogSummary& s) {
  std::ostringstream o;
  o << "path:      " << s.path << "\n"
    << "size:      " << megabytes(static_cast<double>(s.file_bytes)) << " (" << s.file_bytes
    << " bytes)\n"
    << "events:    " << s.events << "\n";
  if (s.events > 0) {
    char d[32];
    std::snprintf(d, sizeof d, "%.1f s", s.durationS());
    o << "start:     " << utcTime(s.first_utime) << "\n"
      << "end:       " << utcTime(s.last_utime) << "\n"
      << "duration:  " << d << "\n";
  }
  if (s.damaged_regions > 0) o << "damaged:   " << s.damaged_regions << " stretches skipped\n";
  size_t width = 7;
  for (const auto& c : s.channels) width = std::max(width, c.name.size());
  char line[512];
  std::snprintf(line, sizeof line, "%-*s %10s %11s %6s %9s  %s\n", static_cast<int>(width),
                "channel", "events", "bytes", "share", "rate", "type");
  o << line;
  for (const auto& c : s.channels) {
    const double share = s.file_bytes > 0 ? 100.0 * c.bytes / s.file_bytes : 0.0;
    char rate[24];
    std::snprintf(rate, sizeof rate, "%.1f Hz", c.rateHz());
    std::snprintf(line, sizeof line, "%-*s %10lld %11s %5.1f%% %9s  %s\n", static_cast<int>(width),
                  c.name.c_str(), static_cast<long long>(c.events),
                  megabytes(static_cast<double>(c.bytes)).c_str(), share, rate,
                  typeList(c).c_str());
    o << line;
  }
  return o.str();
}

}  // namespace tether::logtool
