#pragma once
// The status panel: message time, tracker method and state, accepted/rejected counts,
// progress of the plan and of every process that reports STATUS, and the count of messages
// that could not be decoded.

#include <cstdint>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "viewer/view_state.h"

namespace tether::viewer {

// What the viewer itself knows (not in any message).
struct ViewerFacts {
  std::string source;  // e.g. "live udpm://..." or "log runs/x/session.lcmlog"
  std::string world;   // world name, empty without one
  int64_t frames_rendered = 0;
  int64_t frames_skipped = 0;  // frame stamps without new messages
  int64_t frames_dropped = 0;  // frames not drawn to keep up with the bus (live)
};

struct StatusLine {
  std::string text;
  bool warning = false;  // drawn in the warning colour
};

std::vector<StatusLine> statusLines(const ViewState& s, const ViewerFacts& facts);

// Draws the lines into canvas(area), each shortened with "..." to fit the width.
void drawStatusPanel(cv::Mat& canvas, const cv::Rect& area, const std::vector<StatusLine>& lines);

}  // namespace tether::viewer
