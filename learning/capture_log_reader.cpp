#include "learning/capture_log_reader.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <lcm/lcm-cpp.hpp>
#include <memory>

#include "common/image_codec.h"
#include "common/lcm_log_reader.h"
#include "common/message_validation.h"
#include "tether/capture_t.hpp"

namespace tether::learning {

TrainingSet loadCaptureLog(const std::string& file, const std::string& channel,
                           CaptureLogStats* stats, const LoadProgress& progress) {
  std::unique_ptr<common::LcmLogReader> reader;
  try {
    reader = std::make_unique<common::LcmLogReader>(file);
  } catch (const std::runtime_error& e) {
    throw TrainingSetError(e.what());
  }
  common::LcmLogReader& log = *reader;
  CaptureLogStats local;
  CaptureLogStats& st = stats ? *stats : local;
  TrainingSet set;
  // Progress by file position: the log's size is known, its event count is not.
  const long total = log.size();
  auto bad = [&](const std::string& why) {
    ++st.bad;
    if (st.first_error.empty()) st.first_error = why;
  };
  while (const lcm::LogEvent* ev = log.next()) {
    if (ev->channel != channel) continue;
    ++st.events;
    const std::string where = "event " + std::to_string(ev->eventnum);
    tether::capture_t msg;
    if (msg.decode(ev->data, 0, ev->datalen) != ev->datalen) {
      bad(where + ": capture_t does not decode");
      continue;
    }
    if (const auto e = common::validate(msg)) {  // a hostile host's, not the explorer's
      bad(where + ": " + *e);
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
      set.camera =
          landmarks::CameraInfo::of(ti.image.cols, ti.image.rows, common::intrinsicsOf(msg.image));
    }
    set.images.push_back(std::move(ti));
    if (progress && total > 0) progress(static_cast<size_t>(log.position()), total);
  }
  // In capture order, as a session directory lists them: captures appended to a log after the
  // session (session/capture_log_repair.h) come last in the file but not in time.
  std::stable_sort(
      set.images.begin(), set.images.end(),
      [](const TrainingImage& a, const TrainingImage& b) { return a.utime < b.utime; });
  if (set.images.empty()) {
    throw TrainingSetError("LCM log '" + file + "' holds no usable " + channel + " event (" +
                           std::to_string(st.events) + " seen, " + std::to_string(st.bad) + " bad" +
                           (st.first_error.empty() ? "" : ": " + st.first_error) + ")");
  }
  return set;
}

}  // namespace tether::learning
