#pragma once
// The viewer: feeds messages into a ViewState, decides in message time when a frame is due
// (FrameClock), composes the frame (map, camera images, status panel) and hands it to a
// callback (window, video, PNG files). No bus here: the program subscribes or reads a log and
// calls onMessage() / onEncoded().
//
// Frame layout (pixels): the map (MapRenderer, map.width x map.height) at the top left; right
// of it a column side_width wide with the explorer camera, the base camera (with the helix
// detection when the tracker method is HELIX) and the status panel.

#include <cstdint>
#include <functional>
#include <memory>
#include <opencv2/core.hpp>
#include <string>

#include "sim/world.h"
#include "viewer/frame_clock.h"
#include "viewer/map_renderer.h"
#include "viewer/status_panel.h"
#include "viewer/view_state.h"

namespace tether::viewer {

struct ViewerOptions {
  double fps = 10.0;  // frames per second of message time
  MapOptions map;
  int side_width = 340;  // px
};

class Viewer {
 public:
  using FrameCallback =
      std::function<void(const cv::Mat& frame, int64_t stamp_utime, int64_t index)>;
  enum class Outcome { kApplied, kIgnored, kUndecodable, kInvalid };

  // `world` may be null. Throws std::invalid_argument for bad options.
  Viewer(ViewerOptions options, std::shared_ptr<const sim::World> world, FrameCallback on_frame);

  // A decoded message of `channel`. Images must come with kExplorerCamera or kBaseCamera.
  template <typename Msg>
  Outcome onMessage(Channel channel, const Msg& msg);
  // An encoded message on channel `name` (session prefix removed): decoded by the channel's
  // type; a channel the viewer does not read is ignored; a payload that does not decode is
  // counted, never thrown.
  Outcome onEncoded(const std::string& name, const void* data, int size);

  // Deferred mode (live): frames that come due while messages are arriving are drawn by
  // flush(), once the bus is drained; frames that come due twice before a flush are dropped.
  void setDeferred(bool deferred) { deferred_ = deferred; }
  void flush();
  // End of the stream: draws the last frame if messages arrived since the previous one.
  void finish();

  // The frame for the state as it is now (no callback, no counting).
  cv::Mat compose();

  ViewState& state() { return state_; }
  const ViewState& state() const { return state_; }
  ViewerFacts& facts() { return facts_; }
  const MapRenderer& map() const { return map_; }
  const FrameClock& clock() const { return clock_; }
  cv::Size frameSize() const;
  // Boxes of the side column (frame coordinates).
  cv::Rect explorerCameraArea() const;
  cv::Rect baseCameraArea() const;
  cv::Rect statusArea() const;

 private:
  // False when the message must not be applied (counted as invalid).
  bool beforeMessage(Channel channel, int64_t utime);
  void emit(int64_t stamp, int64_t index);

  ViewerOptions options_;
  std::shared_ptr<const sim::World> world_;
  FrameCallback on_frame_;
  ViewState state_;
  FrameClock clock_;
  MapRenderer map_;
  ViewerFacts facts_;
  bool deferred_ = false;
  bool pending_ = false;
  int64_t pending_index_ = 0;
};

template <typename Msg>
Viewer::Outcome Viewer::onMessage(Channel channel, const Msg& msg) {
  state_.countMessage(channelName(channel));
  if (!beforeMessage(channel, msg.utime)) return Outcome::kInvalid;
  bool ok;
  if constexpr (std::is_same_v<Msg, tether::image_t>) {
    ok = state_.applyImage(channel, msg);
  } else {
    ok = state_.apply(msg);
  }
  return ok ? Outcome::kApplied : Outcome::kInvalid;
}

}  // namespace tether::viewer
