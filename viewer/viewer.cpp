#include "viewer/viewer.h"

#include <opencv2/imgproc.hpp>
#include <stdexcept>
#include <string>

#include "common/laser_scan_lcm.h"
#include "common/lcm_decode.h"
#include "tether/capture_t.hpp"
#include "tether/image_t.hpp"
#include "tether/laser_scan_t.hpp"
#include "tether/occupancy_grid_t.hpp"
#include "tether/plan_t.hpp"
#include "tether/pose_estimate_t.hpp"
#include "tether/status_t.hpp"
#include "tether/tracker_t.hpp"
#include "tether/truth_t.hpp"
#include "tether/visual_fix_t.hpp"
#include "viewer/camera_panel.h"
#include "viewer/draw_style.h"

namespace tether::viewer {

namespace {

// A utime this far beyond the latest one is taken as corrupt rather than as a leap in time.
constexpr int64_t kMaxForwardJumpUs = 24LL * 3600 * 1'000'000;

template <typename Msg>
Viewer::Outcome decodeAndApply(Viewer& v, Channel channel, const std::string& name,
                               const void* data, int size) {
  Msg msg;
  int used = -1;
  try {
    // A corrupt length field can make the generated decoder allocate absurdly and throw.
    if (size >= 0) used = msg.decode(data, 0, size);
  } catch (const std::exception&) {
    used = -1;
  }
  if (used != size) {
    v.state().countMessage(name);
    v.state().countBad(name, "message could not be decoded (" + std::to_string(size) + " bytes)");
    return Viewer::Outcome::kUndecodable;
  }
  return v.onMessage(channel, msg);
}

}  // namespace

Viewer::Viewer(ViewerOptions options, std::shared_ptr<const sim::World> world,
               FrameCallback on_frame)
    : options_(std::move(options)),
      world_(std::move(world)),
      on_frame_(std::move(on_frame)),
      clock_(options_.fps),
      map_(options_.map, world_) {
  if (options_.side_width < 160) {
    throw std::invalid_argument("side panel width " + std::to_string(options_.side_width) +
                                ": expected at least 160 px");
  }
  if (world_) facts_.world = world_->name;
}

cv::Size Viewer::frameSize() const {
  return {options_.map.width + options_.side_width, options_.map.height};
}

cv::Rect Viewer::explorerCameraArea() const {
  const int w = options_.side_width - 8;
  return {options_.map.width + 4, 4, w, w * 3 / 4 + 18};
}

cv::Rect Viewer::baseCameraArea() const {
  const cv::Rect e = explorerCameraArea();
  return {e.x, e.y + e.height + 4, e.width, e.height};
}

cv::Rect Viewer::statusArea() const {
  const cv::Rect b = baseCameraArea();
  const int y = b.y + b.height + 4;
  return {b.x, y, b.width, std::max(0, options_.map.height - y - 4)};
}

bool Viewer::beforeMessage(Channel channel, int64_t utime) {
  if (utime < 0 ||
      (state_.latestUtime() >= 0 && utime > state_.latestUtime() + kMaxForwardJumpUs)) {
    state_.countBad(channelName(channel), "utime " + std::to_string(utime) + " out of range");
    return false;
  }
  switch (clock_.beforeMessage(utime)) {
    case FrameClock::Event::kNone:
      break;
    case FrameClock::Event::kRestarted:
      pending_ = false;
      state_.reset();
      break;
    case FrameClock::Event::kFrameDue:
      if (deferred_) {
        if (pending_) ++facts_.frames_dropped;
        pending_ = true;
        pending_index_ = clock_.due().index;
      } else {
        emit(clock_.due().stamp, clock_.due().index);
      }
      break;
  }
  return true;
}

void Viewer::emit(int64_t stamp, int64_t index) {
  facts_.frames_skipped = clock_.framesSkipped();
  ++facts_.frames_rendered;  // counts the frame being drawn
  const cv::Mat frame = compose();
  if (on_frame_) on_frame_(frame, stamp, index);
}

void Viewer::flush() {
  if (!pending_) return;
  pending_ = false;
  emit(state_.latestUtime(), pending_index_);
}

void Viewer::finish() {
  if (pending_) flush();
  if (const auto due = clock_.finish()) emit(due->stamp, due->index);
}

cv::Mat Viewer::compose() {
  const cv::Size size = frameSize();
  cv::Mat frame(size, CV_8UC3, style::kPanel);
  map_.render(state_).copyTo(frame(cv::Rect(0, 0, options_.map.width, options_.map.height)));

  const int64_t now = state_.latestUtime();
  drawCameraPanel(frame, explorerCameraArea(), "EXPLORER_CAMERA", state_.explorerCamera(), now);
  std::optional<HelixMark> helix;
  if (const auto& tr = state_.tracker();
      tr && tr->valid && tr->method == tether::tracker_t::HELIX && state_.baseCamera() &&
      std::llabs(tr->utime - state_.baseCamera()->utime) <= 1'000'000) {
    helix = HelixMark{tr->phi, tr->rho};
  }
  drawCameraPanel(frame, baseCameraArea(), "BASE_CAMERA", state_.baseCamera(), now, helix);
  const cv::Rect status = statusArea();
  if (status.height > 20) drawStatusPanel(frame, status, statusLines(state_, facts_));
  return frame;
}

Viewer::Outcome Viewer::onEncoded(const std::string& name, const void* data, int size) {
  const auto channel = channelFromName(name);
  if (!channel) {
    state_.countIgnored();
    return Outcome::kIgnored;
  }
  switch (*channel) {
    case Channel::kTruth:
      return decodeAndApply<tether::truth_t>(*this, *channel, name, data, size);
    case Channel::kExplorerPose:
      return decodeAndApply<tether::pose_estimate_t>(*this, *channel, name, data, size);
    case Channel::kTracker:
      return decodeAndApply<tether::tracker_t>(*this, *channel, name, data, size);
    case Channel::kBaseLaser: {
      // A log recorded before the ranges became millimetres holds the float scan.
      tether::laser_scan_f32_t old;
      if (size >= 0 && common::decodeMessage(data, static_cast<size_t>(size), old))
        return onMessage(*channel, common::upgradeLaserScan(old));
      return decodeAndApply<tether::laser_scan_t>(*this, *channel, name, data, size);
    }
    case Channel::kPlan:
      return decodeAndApply<tether::plan_t>(*this, *channel, name, data, size);
    case Channel::kCapture:
      return decodeAndApply<tether::capture_t>(*this, *channel, name, data, size);
    case Channel::kStatus:
      return decodeAndApply<tether::status_t>(*this, *channel, name, data, size);
    case Channel::kExplorerCamera:
    case Channel::kBaseCamera:
      return decodeAndApply<tether::image_t>(*this, *channel, name, data, size);
    case Channel::kVisualFix:
      return decodeAndApply<tether::visual_fix_t>(*this, *channel, name, data, size);
    case Channel::kFloorMap:
      return decodeAndApply<tether::occupancy_grid_t>(*this, *channel, name, data, size);
  }
  return Outcome::kIgnored;
}

}  // namespace tether::viewer
