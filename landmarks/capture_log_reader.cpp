#include "landmarks/capture_log_reader.h"

#include <lcm/lcm-cpp.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "common/image_codec.h"
#include "common/lcm_log_check.h"
#include "tether/capture_t.hpp"

namespace tether::landmarks {

TrainingSet loadCaptureLog(const std::string& file, const std::string& channel,
                           CaptureLogStats* stats, const LoadProgress& progress) {
  lcm::LogFile log(file, "r");
  if (!log.good()) throw TrainingSetError("cannot open LCM log '" + file + "'");
  CaptureLogStats local;
  CaptureLogStats& st = stats ? *stats : local;
  TrainingSet set;
  // Progress by file position: the log's size is known, its event count is not.
  std::FILE* fp = log.getFilePtr();
  long total = 0;
  if (fp) {
    const long here = std::ftell(fp);
    std::fseek(fp, 0, SEEK_END);
    total = std::ftell(fp);
    std::fseek(fp, here, SEEK_SET);
  }
  auto bad = [&](const std::string& why) {
    ++st.bad;
    if (st.first_error.empty()) st.first_error = why;
  };
  // A damaged event header ends the reading (the log is read as cut off there).
  while (const lcm::LogEvent* ev =
             fp && common::nextLogEventFits(fp) ? log.readNextEvent() : nullptr) {
    if (ev->channel != channel) continue;
    ++st.events;
    const std::string where = "event " + std::to_string(ev->eventnum);
    tether::capture_t msg;
    if (msg.decode(ev->data, 0, ev->datalen) != ev->datalen) {
      bad(where + ": capture_t does not decode");
      continue;
    }
    TrainingImage ti;
    try {
      ti.image = common::decodeImage(msg.image);
    } catch (const std::exception& e) {
      bad(where + ": " + e.what());
      continue;
    }
    const auto& p = msg.fused_pose;
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.theta)) {
      bad(where + ": non-finite fused_pose");
      continue;
    }
    if (!set.images.empty() && ti.image.size() != set.images.front().image.size()) {
      bad(where + ": image size differs from the first capture's");
      continue;
    }
    ti.pose = common::Pose2(p.x, p.y, p.theta);
    ti.heading_id = msg.heading_id;
    ti.utime = msg.utime;
    ti.source = file + " " + where + " (capture " + std::to_string(msg.capture_id) + ")";
    if (set.images.empty() && msg.image.fx > 0.0 && msg.image.fy > 0.0) {
      set.camera.width = ti.image.cols;
      set.camera.height = ti.image.rows;
      set.camera.fx = msg.image.fx;
      set.camera.fy = msg.image.fy;
      set.camera.cx = msg.image.cx;
      set.camera.cy = msg.image.cy;
    }
    set.images.push_back(std::move(ti));
    if (progress && fp && total > 0) progress(static_cast<size_t>(std::ftell(fp)), total);
  }
  // In capture order, as a session directory lists them: captures appended to a log after the
  // session (session/capture_log_repair.h) come last in the file but not in time.
  std::stable_sort(
      set.images.begin(), set.images.end(),
      [](const TrainingImage& a, const TrainingImage& b) { return a.utime < b.utime; });
  if (set.images.empty()) {
    throw TrainingSetError("LCM log '" + file + "' holds no usable " + channel + " event (" +
                           std::to_string(st.events) + " seen, " + std::to_string(st.bad) +
                           " bad" + (st.first_error.empty() ? "" : ": " + st.first_error) + ")");
  }
  return set;
}

}  // namespace tether::landmarks
