#include "experiments/experiment_plots.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <opencv2/imgproc.hpp>
#include <utility>

#include "experiments/experiment_stats.h"
#include "session/gnuplot.h"
#include "sim/top_down_map.h"

namespace tether::experiments {

namespace {

const cv::Scalar kTracker(200, 60, 0);          // blue (BGR)
const cv::Scalar kVision(0, 0, 210);            // red
const cv::Scalar kFourView(0, 150, 0);          // green
const cv::Scalar kOdometry(0, 140, 230);        // orange
const cv::Scalar kFused(160, 0, 160);           // purple
const cv::Scalar kTruth(90, 90, 90);            // grey
const cv::Scalar kRejected(150, 150, 150);      // the map had nothing there
const cv::Scalar kRejectedMapped(190, 170, 0);  // the map had landmarks there (teal)

void cross(cv::Mat& img, cv::Point c, int r, const cv::Scalar& col, int th = 2) {
  cv::line(img, c + cv::Point(-r, -r), c + cv::Point(r, r), col, th, cv::LINE_AA);
  cv::line(img, c + cv::Point(-r, r), c + cv::Point(r, -r), col, th, cv::LINE_AA);
}
// Around a rejected view's cross: the view was featureless (LocalizationResult::featureless).
void blankMark(cv::Mat& img, cv::Point c, const cv::Scalar& col) {
  cv::rectangle(img, c - cv::Point(9, 9), c + cv::Point(9, 9), col, 1, cv::LINE_AA);
}
void plus(cv::Mat& img, cv::Point c, int r, const cv::Scalar& col, int th = 2) {
  cv::line(img, c + cv::Point(-r, 0), c + cv::Point(r, 0), col, th, cv::LINE_AA);
  cv::line(img, c + cv::Point(0, -r), c + cv::Point(0, r), col, th, cv::LINE_AA);
}
void triangle(cv::Mat& img, cv::Point c, int r, const cv::Scalar& col, int th = 2) {
  std::vector<cv::Point> p{c + cv::Point(0, -r), c + cv::Point(r, r), c + cv::Point(-r, r)};
  cv::polylines(img, p, true, col, th, cv::LINE_AA);
}
void star(cv::Mat& img, cv::Point c, int r, const cv::Scalar& col) {
  plus(img, c, r, col);
  cross(img, c, r * 3 / 4, col);
}

// A polyline with a dash pattern (lengths in px, alternately drawn and skipped).
void patterned(cv::Mat& img, const std::vector<cv::Point2d>& pts, const std::vector<double>& dash,
               const cv::Scalar& col, int th) {
  if (dash.empty()) {
    for (size_t i = 1; i < pts.size(); ++i) cv::line(img, pts[i - 1], pts[i], col, th, cv::LINE_AA);
    return;
  }
  size_t k = 0;
  double left = dash[0];
  for (size_t i = 1; i < pts.size(); ++i) {
    cv::Point2d a = pts[i - 1];
    const cv::Point2d b = pts[i];
    double seg = std::hypot(b.x - a.x, b.y - a.y);
    while (seg > 1e-9) {
      const double step = std::min(seg, left);
      const cv::Point2d c = a + (b - a) * (step / seg);
      if (k % 2 == 0) cv::line(img, a, c, col, th, cv::LINE_AA);
      a = c;
      seg -= step;
      left -= step;
      if (left <= 1e-9) {
        k = (k + 1) % dash.size();
        left = dash[k];
      }
    }
  }
}

// At least 100 px per metre, and at least ~640 px wide so that small worlds stay readable.
sim::MapTransform figureTransform(const sim::World& world) {
  const auto [lo, hi] = world.bounds();
  const double w = std::max(hi.x() - lo.x(), 0.5);
  return sim::mapTransformFor(world, std::max(100.0, 600.0 / w), 20);
}

cv::Point2d px(const sim::MapTransform& t, const common::Pose2& p) {
  const Eigen::Vector2d v = t.toPixel(p.translation());
  return {v.x(), v.y()};
}

// A band under the map with the title and the legend entries.
cv::Mat withLegend(
    const cv::Mat& map, const std::string& title,
    const std::vector<std::pair<std::string, std::function<void(cv::Mat&, cv::Point)>>>& entries) {
  const int cols = map.cols >= 700 ? 2 : 1;  // one column on narrow maps: labels never overlap
  const int rows = 1 + static_cast<int>((entries.size() + cols - 1) / cols);
  cv::Mat band(22 * rows + 10, map.cols, CV_8UC3, cv::Scalar(255, 255, 255));
  cv::putText(band, title, {10, 18}, cv::FONT_HERSHEY_SIMPLEX, 0.5, cv::Scalar(0, 0, 0), 1,
              cv::LINE_AA);
  for (size_t i = 0; i < entries.size(); ++i) {
    const int col = static_cast<int>(i % cols), row = 1 + static_cast<int>(i / cols);
    const cv::Point at(20 + col * map.cols / 2, 18 + 22 * row);
    entries[i].second(band, at + cv::Point(0, -5));
    cv::putText(band, entries[i].first, at + cv::Point(22, 0), cv::FONT_HERSHEY_SIMPLEX, 0.42,
                cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
  }
  cv::Mat out;
  cv::vconcat(map, band, out);
  return out;
}

}  // namespace

cv::Mat drawPositionsFigure(const sim::World& world, const std::vector<PositionTrial>& trials,
                            const std::string& title, bool four_view) {
  const sim::MapTransform t = figureTransform(world);
  sim::MapStyle style;
  style.labels = false;
  style.starts = false;
  cv::Mat img = sim::drawTopDownMap(world, t, style);
  for (const auto& tr : trials) {
    const cv::Point2d ref =
        tr.tracker.explorer ? px(t, tr.tracker.explorer->pose) : px(t, tr.truth);
    cv::circle(img, px(t, tr.truth), 2, kTruth, -1, cv::LINE_AA);
    if (four_view && tr.four_view && tr.four_view->accepted) {
      const cv::Point2d f = px(t, tr.four_view->pose);
      cv::line(img, ref, f, kFourView, 1, cv::LINE_AA);
      cv::rectangle(img, f - cv::Point2d(4, 4), f + cv::Point2d(4, 4), kFourView, 1, cv::LINE_AA);
    }
    if (tr.vision.accepted) {
      const cv::Point2d v = px(t, tr.vision.pose);
      cv::line(img, ref, v, kVision, 1, cv::LINE_AA);
      cross(img, v, 5, kVision);
    } else {
      // A rejected estimate is no estimate: marked where the robot stood, by whether the map had
      // anything there to localize it with.
      cross(img, ref, 7, tr.landmarks_at_truth < kMinMapLandmarks ? kRejected : kRejectedMapped);
      if (tr.vision.featureless) blankMark(img, ref, kRejected);
    }
    cv::circle(img, ref, 6, tr.tracker.explorer ? kTracker : kTruth, 2, cv::LINE_AA);
  }
  using Entry = std::pair<std::string, std::function<void(cv::Mat&, cv::Point)>>;
  std::vector<Entry> legend{
      {"tracker estimate (o)", [](cv::Mat& m, cv::Point p) { cv::circle(m, p, 6, kTracker, 2); }},
      {"vision estimate, one view (x)", [](cv::Mat& m, cv::Point p) { cross(m, p, 5, kVision); }},
      {"rejected (at the robot), the map has < 5 landmarks in view there",
       [](cv::Mat& m, cv::Point p) { cross(m, p, 5, kRejected); }},
      {"rejected (at the robot), the map has landmarks there",
       [](cv::Mat& m, cv::Point p) { cross(m, p, 5, kRejectedMapped); }},
      {"rejected, and the view is featureless (a blank surface)",
       [](cv::Mat& m, cv::Point p) {
         cross(m, p, 5, kRejected);
         blankMark(m, p, kRejected);
       }},
      {"truth (dot)", [](cv::Mat& m, cv::Point p) { cv::circle(m, p, 2, kTruth, -1); }}};
  if (four_view) {
    legend.push_back({"four views fused", [](cv::Mat& m, cv::Point p) {
                        cv::rectangle(m, p - cv::Point(4, 4), p + cv::Point(4, 4), kFourView, 1);
                      }});
  }
  return withLegend(img, title, legend);
}

cv::Mat drawWalkFigure(const sim::World& world, const WalkResult& walk, const std::string& title) {
  const sim::MapTransform t = figureTransform(world);
  sim::MapStyle style;
  style.labels = false;
  style.starts = false;
  cv::Mat img = sim::drawTopDownMap(world, t, style);
  std::vector<cv::Point2d> odo, trk, vis, fus, tru;
  for (const auto& s : walk.stops) {
    odo.push_back(px(t, s.odometry));
    if (s.tracker) trk.push_back(px(t, s.tracker->pose));
    if (s.vision.accepted) vis.push_back(px(t, s.vision.pose));  // rejected: not an estimate
    fus.push_back(px(t, s.fused));
    tru.push_back(px(t, s.truth));
  }
  patterned(img, tru, {2, 4}, kTruth, 1);
  patterned(img, odo, {10, 6}, kOdometry, 2);
  patterned(img, trk, {}, kTracker, 2);
  patterned(img, vis, {10, 4, 2, 4}, kVision, 2);
  patterned(img, fus, {}, kFused, 1);
  for (size_t i = 0; i < walk.stops.size(); ++i) {
    triangle(img, odo[i], 5, kOdometry);
    cv::circle(img, fus[i], 3, kFused, -1, cv::LINE_AA);
  }
  for (const auto& p : vis) cv::circle(img, p, 5, kVision, 2, cv::LINE_AA);
  // Where the one view was rejected: the estimate of looking again, if that was accepted.
  bool looked_again = false;
  for (const auto& s : walk.stops) {
    if (s.vision.accepted || !s.look_again.accepted) continue;
    const cv::Point2d p = px(t, s.look_again.pose);
    cv::rectangle(img, p - cv::Point2d(5, 5), p + cv::Point2d(5, 5), kFourView, 2, cv::LINE_AA);
    looked_again = true;
  }
  for (const auto& p : trk) plus(img, p, 6, kTracker);
  if (!walk.stops.empty()) {
    star(img, walk.stops.front().tracker ? trk.front() : tru.front(), 9, cv::Scalar(0, 0, 0));
  }
  using Entry = std::pair<std::string, std::function<void(cv::Mat&, cv::Point)>>;
  std::vector<Entry> legend{
      {"odometry (triangles, dashed)",
       [](cv::Mat& m, cv::Point p) { triangle(m, p, 5, kOdometry); }},
      {"robot tracker (+, solid)", [](cv::Mat& m, cv::Point p) { plus(m, p, 6, kTracker); }},
      {"vision, accepted fixes (o, dash-dotted)",
       [](cv::Mat& m, cv::Point p) { cv::circle(m, p, 5, kVision, 2); }},
      {"vision + odometry EKF (dots)",
       [](cv::Mat& m, cv::Point p) { cv::circle(m, p, 3, kFused, -1); }},
      {"truth (dotted)",
       [](cv::Mat& m, cv::Point p) {
         cv::line(m, p - cv::Point(8, 0), p + cv::Point(8, 0), kTruth, 1);
       }},
      {"start (*)", [](cv::Mat& m, cv::Point p) { star(m, p, 8, cv::Scalar(0, 0, 0)); }}};
  if (looked_again) {
    legend.push_back(
        {"view rejected; looking again (square, not fused)", [](cv::Mat& m, cv::Point p) {
           cv::rectangle(m, p - cv::Point(5, 5), p + cv::Point(5, 5), kFourView, 2);
         }});
  }
  return withLegend(img, title, legend);
}

cv::Mat drawMapCoverage(const sim::World& world, const localization::MapLocalizer& localizer,
                        double cell_m) {
  const sim::MapTransform t = figureTransform(world);
  sim::MapStyle style;
  style.labels = false;
  style.starts = false;
  const cv::Mat base = sim::drawTopDownMap(world, t, style);
  // Colour by count: red (0) through yellow (5) to green (kFull and more).
  constexpr int kFull = 30;
  auto colour = [](int n) {
    if (n < kMinMapLandmarks) return cv::Scalar(60, 60, 220);
    const double f =
        std::min(1.0, static_cast<double>(n - kMinMapLandmarks) / (kFull - kMinMapLandmarks));
    return cv::Scalar(60, 200, 230 - 170 * f);  // yellow to green (BGR)
  };
  std::vector<cv::Mat> panels;
  for (const auto& h : localizer.map().headings) {
    if (h.landmarks.empty()) continue;
    cv::Mat cells = base.clone();
    const landmarks::PoseBounds& b = h.bounds;
    for (double y = b.y_min; y <= b.y_max + 1e-9; y += cell_m) {
      for (double x = b.x_min; x <= b.x_max + 1e-9; x += cell_m) {
        if (world.insideBox({x, y})) continue;
        const int n = localizer.expectedInView(common::Pose2(x, y, h.reference_theta));
        const Eigen::Vector2d a = t.toPixel({x - 0.5 * cell_m, y - 0.5 * cell_m});
        const Eigen::Vector2d c = t.toPixel({x + 0.5 * cell_m, y + 0.5 * cell_m});
        cv::rectangle(cells, cv::Point2d(a.x(), a.y()), cv::Point2d(c.x(), c.y()), colour(n),
                      cv::FILLED);
      }
    }
    cv::Mat panel;
    cv::addWeighted(cells, 0.6, base, 0.4, 0.0, panel);
    // The viewing direction, from the panel's centre.
    const cv::Point centre(panel.cols / 2, panel.rows / 2);
    const double r = 0.15 * std::min(panel.cols, panel.rows);
    const cv::Point tip(static_cast<int>(centre.x + r * std::cos(h.reference_theta)),
                        static_cast<int>(centre.y - r * std::sin(h.reference_theta)));
    cv::arrowedLine(panel, centre, tip, cv::Scalar(0, 0, 0), 3, cv::LINE_AA, 0, 0.25);
    const std::string label =
        "looking at " +
        std::to_string(static_cast<int>(std::lround(common::rad2deg(h.reference_theta)))) +
        " deg: " + std::to_string(h.landmarks.size()) + " landmarks";
    cv::putText(panel, label, cv::Point(10, 16), cv::FONT_HERSHEY_SIMPLEX, 0.5, cv::Scalar(0, 0, 0),
                1, cv::LINE_AA);
    panels.push_back(panel);
  }
  if (panels.empty()) return base;
  cv::Mat row;
  cv::hconcat(panels, row);
  using Entry = std::pair<std::string, std::function<void(cv::Mat&, cv::Point)>>;
  auto swatch = [](const cv::Scalar& c) {
    return [c](cv::Mat& m, cv::Point p) {
      cv::rectangle(m, p - cv::Point(6, 6), p + cv::Point(6, 6), c, cv::FILLED);
    };
  };
  const std::vector<Entry> legend{
      {"under 5 landmarks expected in view: a view there is rejected", swatch(colour(0))},
      {"5 landmarks", swatch(colour(kMinMapLandmarks))},
      {std::to_string(kFull) + " landmarks or more", swatch(colour(kFull))}};
  return withLegend(row, "Map coverage: landmarks the localizer expects in view, per direction",
                    legend);
}

bool plotPositionErrorCdf(const std::vector<PositionTrial>& trials, const std::string& png,
                          std::string* error) {
  auto cdf = [](std::vector<double> e, const std::string& name) {
    session::Series s;
    s.title = name;
    std::sort(e.begin(), e.end());
    for (size_t i = 0; i < e.size(); ++i) {
      s.points.push_back({e[i], static_cast<double>(i + 1) / e.size()});
    }
    s.style = "steps lw 2";
    return s;
  };
  std::vector<double> v, f, n, o;
  for (const auto& t : trials) {
    if (t.vision.accepted) v.push_back(positionErrorCm(t.vision.pose, t.truth));
    if (t.four_view && t.four_view->accepted)
      f.push_back(positionErrorCm(t.four_view->pose, t.truth));
    if (t.retrieval.index >= 0) n.push_back(positionErrorCm(t.retrieval.pose, t.truth));
    o.push_back(positionErrorCm(t.odometry, t.truth));
  }
  session::Chart c;
  c.title = "Position error against the truth (accepted estimates)";
  c.xlabel = "error (cm)";
  c.ylabel = "fraction of positions";
  if (!v.empty()) c.series.push_back(cdf(v, "vision, one view"));
  if (!f.empty()) c.series.push_back(cdf(f, "vision, four views fused"));
  if (!n.empty()) c.series.push_back(cdf(n, "nearest-neighbour retrieval"));
  if (!o.empty()) c.series.push_back(cdf(o, "odometry only"));
  return session::plotChart(c, png, error);
}

bool plotWalkErrors(const WalkResult& walk, const std::string& png, std::string* error) {
  session::Chart c;
  c.title = "Random walk: position error against the truth at each stop";
  c.xlabel = "stop (0 = start)";
  c.ylabel = "error (cm)";
  session::Series o{"odometry", {}, "linespoints lw 2"}, v{"vision", {}, "linespoints lw 2"},
      f{"vision + odometry (EKF)", {}, "linespoints lw 2"}, t{"robot tracker", {}, "linespoints"};
  session::Series pf{"peer (features) + odometry (the same EKF)", {}, "linespoints lw 2 dt 2"};
  for (size_t i = 0; i < walk.stops.size(); ++i) {
    const auto& s = walk.stops[i];
    const double k = static_cast<double>(i);
    o.points.push_back({k, positionErrorCm(s.odometry, s.truth)});
    v.points.push_back({k, positionErrorCm(s.vision.pose, s.truth)});
    f.points.push_back({k, positionErrorCm(s.fused, s.truth)});
    if (s.tracker) t.points.push_back({k, positionErrorCm(s.tracker->pose, s.truth)});
    if (s.peer) pf.points.push_back({k, positionErrorCm(s.peer->fused, s.truth)});
  }
  c.series = {o, v, f, t};
  if (!pf.points.empty()) c.series.push_back(pf);
  return session::plotChart(c, png, error);
}

}  // namespace tether::experiments
