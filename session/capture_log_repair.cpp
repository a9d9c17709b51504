#include "session/capture_log_repair.h"

#include <algorithm>
#include <filesystem>
#include <lcm/lcm-cpp.hpp>
#include <map>
#include <opencv2/imgcodecs.hpp>
#include <set>
#include <stdexcept>

#include "common/channels.h"
#include "common/image_codec.h"
#include "common/lcm_convert.h"
#include "common/lcm_log_reader.h"
#include "common/message_validation.h"
#include "explorer_robot/capture_store.h"
#include "tether/capture_t.hpp"

namespace tether::session {

namespace fs = std::filesystem;

namespace {

// What the log holds: capture ids seen, the camera of one capture, the last time stamp.
struct LoggedCaptures {
  std::map<int64_t, int> events_by_id;
  bool have_camera = false;
  tether::image_t camera{};  // metadata of a logged image (payload cleared)
  int64_t last_timestamp = 0;
};

LoggedCaptures readLoggedCaptures(const std::string& log_path, const std::string& channel) {
  common::LcmLogReader log(log_path);
  LoggedCaptures out;
  while (const lcm::LogEvent* ev = log.next()) {
    out.last_timestamp = std::max(out.last_timestamp, ev->timestamp);
    if (ev->channel != channel) continue;
    tether::capture_t m;
    bool ok = false;
    try {
      ok = m.decode(ev->data, 0, ev->datalen) == ev->datalen;
    } catch (const std::exception&) {
      ok = false;  // a damaged event counts as missing
    }
    if (!ok || common::validate(m)) continue;  // forged by a hostile host: not a capture
    ++out.events_by_id[m.capture_id];
    if (!out.have_camera) {
      out.camera = m.image;
      out.camera.data.clear();
      out.camera.size = 0;
      out.have_camera = true;
    }
  }
  return out;
}

CaptureLogCheck compare(const LoggedCaptures& logged,
                        const std::vector<explorer_robot::CaptureRecord>& records) {
  CaptureLogCheck c;
  c.captures = static_cast<int>(records.size());
  for (const auto& r : records) {
    if (logged.events_by_id.count(r.capture_id))
      ++c.in_log;
    else
      c.missing_ids.push_back(r.capture_id);
  }
  std::sort(c.missing_ids.begin(), c.missing_ids.end());
  c.missing = c.captures - c.in_log;
  for (const auto& [id, n] : logged.events_by_id) c.duplicate_events += n - 1;
  return c;
}

tether::capture_t captureFromStore(const explorer_robot::CaptureRecord& r,
                                   const std::string& session_dir, const LoggedCaptures& logged) {
  const std::string file = (fs::path(session_dir) / "captures" / r.file).string();
  const cv::Mat img = cv::imread(file, cv::IMREAD_GRAYSCALE);
  if (img.empty()) throw std::runtime_error("cannot read capture image " + file);
  tether::capture_t c{};
  c.utime = r.utime;
  c.capture_id = r.capture_id;
  c.leg = r.leg;
  c.waypoint_id = r.waypoint_id;
  c.heading_id = r.heading_id;
  const tether::image_t& k = logged.camera;
  c.image = common::encodeImage(img, tether::image_t::PNG, r.utime, {k.fx, k.fy, k.cx, k.cy}, k.pan,
                                k.request_id);
  c.fused_pose = common::toLcm(r.fused);
  common::covToArray(r.fused_cov, c.fused_cov);
  c.odometry_pose = common::toLcm(r.odometry);
  c.tracker_valid = r.tracker_valid;
  c.tracker_pose = common::toLcm(r.tracker);
  for (double& v : c.tracker_cov) v = 0.0;
  return c;
}

}  // namespace

CaptureLogCheck checkCaptureLog(const std::string& log_path, const std::string& session_dir,
                                const std::string& prefix) {
  const explorer_robot::CaptureStore store(session_dir);
  return compare(readLoggedCaptures(log_path, prefix + common::channels::kCapture),
                 store.records());
}

CaptureLogCheck completeCaptureLog(const std::string& log_path, const std::string& session_dir,
                                   const std::string& prefix) {
  const std::string channel = prefix + common::channels::kCapture;
  const explorer_robot::CaptureStore store(session_dir);
  const LoggedCaptures logged = readLoggedCaptures(log_path, channel);
  const CaptureLogCheck before = compare(logged, store.records());
  if (before.missing == 0) return before;
  const std::string last_part = common::logParts(log_path).back();
  lcm::LogFile out(last_part, "a");
  if (!out.good()) throw std::runtime_error("cannot append to LCM log " + last_part);
  const std::set<int64_t> missing(before.missing_ids.begin(), before.missing_ids.end());
  for (const auto& r : store.records()) {
    if (!missing.count(r.capture_id)) continue;
    const tether::capture_t c = captureFromStore(r, session_dir, logged);
    std::vector<uint8_t> buf(c.getEncodedSize());
    c.encode(buf.data(), 0, static_cast<int>(buf.size()));
    lcm::LogEvent ev;
    ev.eventnum = 0;  // numbered by the writer
    ev.timestamp = logged.last_timestamp;
    ev.channel = channel;
    ev.datalen = static_cast<int32_t>(buf.size());
    ev.data = buf.data();
    if (out.writeEvent(&ev) != 0) throw std::runtime_error("cannot append to LCM log " + last_part);
  }
  return before;
}

}  // namespace tether::session
