#include "viewer/status_panel.h"

#include <cstdarg>
#include <cstdio>
#include <opencv2/imgproc.hpp>

#include "viewer/draw_style.h"

namespace tether::viewer {

namespace {

std::string format(const char* fmt, ...) __attribute__((format(printf, 1, 2)));
std::string format(const char* fmt, ...) {
  char buf[512];
  va_list args;
  va_start(args, fmt);
  std::vsnprintf(buf, sizeof buf, fmt, args);
  va_end(args);
  return buf;
}

const char* methodName(int8_t method) {
  if (method == tether::tracker_t::LASER) return "LASER";
  if (method == tether::tracker_t::HELIX) return "HELIX";
  return "unknown method";
}

std::string sourcesText(int32_t sources) {
  std::string out;
  auto add = [&](int32_t bit, const char* name) {
    if (sources & bit) out += (out.empty() ? "" : "+") + std::string(name);
  };
  add(tether::pose_estimate_t::ODOMETRY, "odometry");
  add(tether::pose_estimate_t::TRACKER, "tracker");
  add(tether::pose_estimate_t::VISUAL, "visual");
  add(tether::pose_estimate_t::RANGE_BEARING, "range-bearing");
  return out.empty() ? "none" : out;
}

std::string fitWidth(const std::string& text, int width) {
  auto w = [](const std::string& t) {
    return cv::getTextSize(t, style::kFont, style::kFontScale, 1, nullptr).width;
  };
  if (w(text) <= width) return text;
  std::string t = text;
  while (!t.empty() && w(t + "...") > width) t.pop_back();
  return t + "...";
}

int textWidth(const std::string& t) {
  return cv::getTextSize(t, style::kFont, style::kFontScale, 1, nullptr).width;
}

// Splits at spaces into lines that fit; continuation lines are indented.
std::vector<std::string> wrapWidth(const std::string& text, int width) {
  std::vector<std::string> out;
  std::string current;
  size_t pos = 0;
  while (pos <= text.size()) {
    size_t end = text.find(' ', pos + 1);
    if (end == std::string::npos) end = text.size();
    const std::string word = text.substr(pos, end - pos);
    if (!current.empty() && textWidth(current + word) > width) {
      out.push_back(current);
      current = "    " + (word.empty() || word[0] != ' ' ? word : word.substr(1));
    } else {
      current += word;
    }
    if (end == text.size()) break;
    pos = end;
  }
  if (!current.empty() || out.empty()) out.push_back(current);
  return out;
}

}  // namespace

std::vector<StatusLine> statusLines(const ViewState& s, const ViewerFacts& facts) {
  std::vector<StatusLine> lines;
  auto add = [&](std::string text, bool warning = false) {
    lines.push_back({std::move(text), warning});
  };
  add(format("t = %.2f s (message time)%s%s", s.sessionSeconds(),
             facts.world.empty() ? "" : ", world ", facts.world.c_str()));
  if (!facts.source.empty()) add(facts.source);

  if (const auto& tr = s.tracker()) {
    if (tr->valid) {
      add(format("tracker: %s, tracking, rho %.2f m, q %.2f, %d beams", methodName(tr->method),
                 tr->rho, tr->quality, tr->num_used));
    } else {
      add(format("tracker: %s, NOT VALID: %s", methodName(tr->method),
                 tr->reason.empty() ? "no reason given" : tr->reason.c_str()),
          true);
    }
    int64_t invalid = 0;
    std::string reasons;
    for (const auto& kv : s.trackerInvalidReasons()) {
      invalid += kv.second;
      reasons += (reasons.empty() ? "" : ", ") + kv.first + " " + std::to_string(kv.second);
    }
    add(format("  fixes: %lld valid, %lld not%s%s%s", static_cast<long long>(s.trackerValidCount()),
               static_cast<long long>(invalid), reasons.empty() ? "" : " (", reasons.c_str(),
               reasons.empty() ? "" : ")"));
  } else {
    add("tracker: no message yet");
  }

  if (const auto& ep = s.explorerPose()) {
    add(format("explorer filter: %d accepted, %d rejected; %s", ep->updates_accepted,
               ep->updates_rejected, sourcesText(ep->sources).c_str()));
  }
  if (s.visualFixAccepted() + s.visualFixRejected() > 0) {
    add(format("visual fixes: %lld accepted, %lld rejected",
               static_cast<long long>(s.visualFixAccepted()),
               static_cast<long long>(s.visualFixRejected())));
  }
  if (const auto& plan = s.plan()) {
    int leg = -1;
    if (plan->waypoints_done >= 0 && plan->waypoints_done < plan->num_waypoints) {
      leg = plan->waypoints[plan->waypoints_done].leg;
    }
    add(format("plan: %d/%d waypoints done%s, %d legs, %zu captures", plan->waypoints_done,
               plan->num_waypoints, leg >= 0 ? (", leg " + std::to_string(leg + 1)).c_str() : "",
               plan->num_legs, s.captures().size()));
  } else if (!s.captures().empty()) {
    add(format("captures: %zu", s.captures().size()));
  }
  for (const auto& kv : s.status()) {
    const auto& st = kv.second;
    std::string line = kv.first + ": " + st.state;
    if (st.total > 0) line += format(" %d/%d", st.done, st.total);
    if (!st.detail.empty()) line += " - " + st.detail;
    const bool bad = st.state == "error" || st.state == "lost";
    add(line, bad);
    if (st.num_counters > 0) {
      std::string counters = " ";
      for (int i = 0; i < st.num_counters; ++i) {
        counters += " " + st.counter_names[i] + "=" + std::to_string(st.counter_values[i]);
      }
      add(counters);
    }
  }
  const int64_t bad = s.badCount();
  add(format("undecodable/invalid messages: %lld", static_cast<long long>(bad)), bad > 0);
  if (bad > 0 && !s.lastError().empty()) add("  last: " + s.lastError(), true);
  add(format("frames: %lld drawn, %lld skipped, %lld dropped",
             static_cast<long long>(facts.frames_rendered),
             static_cast<long long>(facts.frames_skipped),
             static_cast<long long>(facts.frames_dropped)));
  return lines;
}

void drawStatusPanel(cv::Mat& canvas, const cv::Rect& area, const std::vector<StatusLine>& lines) {
  cv::Mat box = canvas(area);
  box.setTo(style::kPanel);
  int y = 14;
  for (const auto& line : lines) {
    for (const auto& piece : wrapWidth(line.text, area.width - 8)) {
      if (y > area.height - 3) return;
      cv::putText(box, fitWidth(piece, area.width - 8), cv::Point(4, y), style::kFont,
                  style::kFontScale, line.warning ? style::kWarning : style::kText, 1, cv::LINE_AA);
      y += style::kLineHeight;
    }
  }
}

}  // namespace tether::viewer
