#include "logtool/log_check.h"

#include <algorithm>
#include <filesystem>
#include <set>
#include <sstream>
#include <stdexcept>

#include "common/channels.h"
#include "common/lcm_log_reader.h"
#include "common/message_validation.h"
#include "explorer_robot/capture_store.h"
#include "relay/channel_types.h"

namespace tether::logtool {

namespace fs = std::filesystem;

namespace {

enum class Verdict { kAccepted, kUndecodable, kInvalid };

template <typename Msg>
Verdict judge(const lcm::LogEvent& ev, Msg& m) {
  if (!common::decodeEvent(ev, m)) return Verdict::kUndecodable;
  return common::validate(m) ? Verdict::kInvalid : Verdict::kAccepted;
}

// BASE_LASER holds either laser type: today's, or the float one of older logs.
Verdict judgeLaser(const lcm::LogEvent& ev) {
  tether::laser_scan_t m;
  const Verdict v = judge(ev, m);
  if (v != Verdict::kUndecodable) return v;
  tether::laser_scan_f32_t old;
  return judge(ev, old);
}

std::vector<explorer_robot::CaptureRecord> readCaptureIndex(const std::string& dir) {
  const fs::path index = fs::path(dir) / "captures" / "index.csv";
  // CaptureStore would create a missing directory: a check only reads.
  if (!fs::is_regular_file(index))
    throw std::runtime_error("no capture index '" + index.string() + "' in the session");
  return explorer_robot::CaptureStore(dir).records();
}

void compareCaptures(const std::map<int64_t, int>& logged,
                     const std::vector<explorer_robot::CaptureRecord>& index, LogCheck& c) {
  c.captures_checked = true;
  c.captures_indexed = static_cast<int>(index.size());
  std::set<int64_t> indexed;
  for (const auto& r : index) {
    indexed.insert(r.capture_id);
    if (logged.count(r.capture_id))
      ++c.captures_in_log;
    else
      c.missing_capture_ids.push_back(r.capture_id);
  }
  std::sort(c.missing_capture_ids.begin(), c.missing_capture_ids.end());
  for (const auto& [id, n] : logged) {
    c.duplicate_capture_events += n - 1;
    if (!indexed.count(id)) c.unindexed_capture_ids.push_back(id);
  }
}

}  // namespace

bool LogCheck::ok() const {
  return undecodable.empty() && invalid.empty() && time_back == 0 && damaged_regions == 0 &&
         missing_capture_ids.empty() && unindexed_capture_ids.empty();
}

LogCheck checkLog(const std::string& path, const LogCheckOptions& options,
                  const ProgressFn& progress) {
  // Read first, so that a session without an index fails before a long pass over its log.
  std::vector<explorer_robot::CaptureRecord> index;
  if (!options.session_dir.empty()) index = readCaptureIndex(options.session_dir);
  const auto& names = relay::tetherChannels();
  const std::set<std::string> tether_channels(names.begin(), names.end());
  common::LcmLogReader log(path);
  LogCheck c;
  std::map<int64_t, int> capture_events;
  const auto tolerance_us = static_cast<int64_t>(1e6 * options.time_tolerance_s);
  int64_t latest = 0;
  for (const lcm::LogEvent* ev; (ev = log.next()); ++c.events) {
    const int64_t back = c.events > 0 ? latest - ev->timestamp : 0;
    if (back > tolerance_us) {
      if (c.time_back++ == 0) c.first_time_back_event = c.events;
      c.largest_step_back_us = std::max(c.largest_step_back_us, back);
    } else if (back > 0) {
      ++c.time_jitter;
    }
    latest = c.events > 0 ? std::max(latest, ev->timestamp) : ev->timestamp;
    if (c.events % 4096 == 0 && progress) progress(log.position(), log.size());
    const bool prefixed = ev->channel.rfind(options.prefix, 0) == 0;
    const std::string name = prefixed ? ev->channel.substr(options.prefix.size()) : "";
    if (!tether_channels.count(name)) {
      ++c.foreign[ev->channel];
      continue;
    }
    Verdict v;
    if (name == common::channels::kBaseLaser) {
      v = judgeLaser(*ev);
    } else if (name == common::channels::kCapture) {
      tether::capture_t m;
      v = judge(*ev, m);
      if (v == Verdict::kAccepted) ++capture_events[m.capture_id];
    } else {
      v = relay::withChannelType(name, [&](auto m) { return judge(*ev, m); });
    }
    if (v == Verdict::kUndecodable) ++c.undecodable[ev->channel];
    if (v == Verdict::kInvalid) ++c.invalid[ev->channel];
  }
  if (progress) progress(log.size(), log.size());
  c.damaged_regions = log.damagedRegions();
  c.last_damage = log.lastDamage();
  if (!options.session_dir.empty()) compareCaptures(capture_events, index, c);
  return c;
}

nlohmann::json checkJson(const LogCheck& c) {
  nlohmann::json j = {{"ok", c.ok()},
                      {"events", c.events},
                      {"undecodable", c.undecodable},
                      {"invalid", c.invalid},
                      {"foreign", c.foreign},
                      {"time_back", c.time_back},
                      {"time_jitter", c.time_jitter},
                      {"first_time_back_event", c.first_time_back_event},
                      {"largest_step_back_us", c.largest_step_back_us},
                      {"damaged_regions", c.damaged_regions},
                      {"last_damage", c.last_damage}};
  if (c.captures_checked) {
    j["captures"] = {{"indexed", c.captures_indexed},
                     {"in_log", c.captures_in_log},
                     {"missing_ids", c.missing_capture_ids},
                     {"unindexed_ids", c.unindexed_capture_ids},
                     {"duplicate_events", c.duplicate_capture_events}};
  }
  return j;
}

namespace {
std::string counts(const std::map<std::string, int64_t>& m) {
  std::string out;
  for (const auto& [k, n] : m) out += (out.empty() ? "" : ", ") + k + " " + std::to_string(n);
  return out;
}
std::string ids(const std::vector<int64_t>& v) {
  std::string out;
  for (size_t i = 0; i < v.size() && i < 20; ++i) out += (i ? " " : "") + std::to_string(v[i]);
  return v.size() > 20 ? out + " ..." : out;
}
}  // namespace

std::string checkText(const LogCheck& c) {
  std::ostringstream o;
  o << c.events << " events\n";
  if (!c.undecodable.empty()) o << "undecodable: " << counts(c.undecodable) << "\n";
  if (!c.invalid.empty()) o << "invalid: " << counts(c.invalid) << "\n";
  if (!c.foreign.empty()) o << "not tether channels (not a problem): " << counts(c.foreign) << "\n";
  if (c.time_back > 0) {
    o << "time goes back: " << c.time_back << " events, first at event " << c.first_time_back_event
      << ", by up to " << 1e-6 * c.largest_step_back_us << " s\n";
  }
  if (c.damaged_regions > 0)
    o << "damaged: " << c.damaged_regions << " stretches, the last: " << c.last_damage << "\n";
  if (c.captures_checked) {
    o << "captures: " << c.captures_in_log << " of " << c.captures_indexed
      << " indexed captures in the log";
    if (!c.missing_capture_ids.empty()) o << "; missing " << ids(c.missing_capture_ids);
    if (!c.unindexed_capture_ids.empty()) o << "; not indexed " << ids(c.unindexed_capture_ids);
    if (c.duplicate_capture_events > 0) o << "; " << c.duplicate_capture_events << " repeated";
    o << "\n";
  }
  o << (c.ok() ? "ok" : "problems found") << "\n";
  return o.str();
}

}  // namespace tether::logtool
