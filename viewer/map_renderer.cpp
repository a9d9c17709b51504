#include "viewer/map_renderer.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <opencv2/imgproc.hpp>
#include <stdexcept>
#include <string>
#include <vector>

#include "common/laser_scan_lcm.h"
#include "common/lcm_convert.h"
#include "sim/top_down_map.h"
#include "viewer/draw_style.h"

namespace tether::viewer {

namespace {

using common::Pose2;
using Eigen::Vector2d;

Vector2d headingVector(double theta) { return {std::cos(theta), std::sin(theta)}; }

int radiusPx(const MapTransform& t, double radius_m) {
  return std::max(4, static_cast<int>(std::lround(radius_m * t.scale())));
}

// The 2-sigma ellipse of the position block, and lines at theta +- 2 sigma_theta.
void drawCovariance(cv::Mat& img, const MapTransform& t, const Pose2& pose,
                    const Eigen::Matrix3d& cov, double radius_m, const cv::Scalar& color) {
  if (!cov.allFinite()) return;
  const Eigen::Matrix2d c =
      0.5 * (cov.topLeftCorner<2, 2>() + cov.topLeftCorner<2, 2>().transpose());
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig(c);
  if (eig.info() != Eigen::Success) return;
  const Eigen::Vector2d lambda = eig.eigenvalues().cwiseMax(0.0);
  const Eigen::Vector2d major = eig.eigenvectors().col(1);
  constexpr double kMaxAxisPx = 1e5;  // a diverged filter must not ask OpenCV for a huge ellipse
  const double a = std::min(kMaxAxisPx, 2.0 * std::sqrt(lambda(1)) * t.scale());
  const double b = std::min(kMaxAxisPx, 2.0 * std::sqrt(lambda(0)) * t.scale());
  if (a >= 1.0) {
    // Image v grows downwards, so angles flip sign.
    const double angle_deg = -std::atan2(major.y(), major.x()) * 180.0 / common::kPi;
    cv::ellipse(
        img, t.toPoint(pose.translation()),
        cv::Size(static_cast<int>(std::lround(a)), std::max(1, static_cast<int>(std::lround(b)))),
        angle_deg, 0.0, 360.0, color, 1, cv::LINE_AA);
  }
  const double sigma_theta = std::sqrt(std::max(0.0, cov(2, 2)));
  if (sigma_theta > 1e-3) {
    const double len = 2.5 * radius_m;
    for (double sign : {-1.0, 1.0}) {
      const double th = pose.theta + sign * std::min(common::kPi, 2.0 * sigma_theta);
      cv::line(img, t.toPoint(pose.translation()),
               t.toPoint(pose.translation() + len * headingVector(th)), color, 1, cv::LINE_AA);
    }
  }
}

// A robot: a body circle (filled or outlined) and a heading tick that starts off-centre, so
// that the pixel at the pose shows the body's colour.
void drawRobot(cv::Mat& img, const MapTransform& t, const Pose2& pose, double radius_m,
               const cv::Scalar& color, bool filled, const std::string& label,
               bool label_below = false) {
  const cv::Point c = t.toPoint(pose.translation());
  const int r = radiusPx(t, radius_m);
  cv::circle(img, c, r, color, filled ? cv::FILLED : 2, cv::LINE_AA);
  if (filled) cv::circle(img, c, r, cv::Scalar(40, 40, 40), 1, cv::LINE_AA);
  const Vector2d dir = headingVector(pose.theta);
  const double r_m = r / t.scale();
  cv::line(img, t.toPoint(pose.translation() + 0.45 * r_m * dir),
           t.toPoint(pose.translation() + 1.5 * r_m * dir), filled ? cv::Scalar(20, 20, 20) : color,
           2, cv::LINE_AA);
  if (!label.empty()) {
    // Right of the body, or left of it near the right edge.
    const int w = cv::getTextSize(label, style::kFont, style::kFontScale, 1, nullptr).width;
    const int dy = label_below ? r + 10 : -r;
    const cv::Point at =
        c.x + r + 4 + w < img.cols ? c + cv::Point(r + 4, dy) : c + cv::Point(-r - 4 - w, dy);
    cv::putText(img, label, at, style::kFont, style::kFontScale, color, 1, cv::LINE_AA);
  }
}

void drawTrack(cv::Mat& img, const MapTransform& t, const Track& track, const cv::Scalar& color,
               int thickness) {
  if (track.points().size() < 2) return;
  std::vector<cv::Point> pts;
  pts.reserve(track.points().size());
  for (const auto& p : track.points()) pts.push_back(t.toPoint(p));
  cv::polylines(img, pts, false, color, thickness, cv::LINE_AA);
}

void drawTriangle(cv::Mat& img, const MapTransform& t, const Pose2& pose, double size_m,
                  const cv::Scalar& color, bool filled) {
  std::vector<cv::Point> tri;
  for (double a : {0.0, 2.4, -2.4}) {
    tri.push_back(t.toPoint(pose.translation() + size_m * headingVector(pose.theta + a)));
  }
  if (filled) {
    cv::fillConvexPoly(img, tri, color, cv::LINE_AA);
  } else {
    cv::polylines(img, tri, true, color, 2, cv::LINE_AA);
  }
}

void drawGrid(cv::Mat& img, const MapTransform& t) {
  const MetricBounds v = t.visible();
  if (v.empty) return;
  const double step = t.scale() < 15.0 ? 5.0 : 1.0;  // m
  for (double x = std::ceil(v.min.x() / step) * step; x <= v.max.x(); x += step) {
    cv::line(img, t.toPoint(x, v.min.y()), t.toPoint(x, v.max.y()), style::kGrid, 1);
  }
  for (double y = std::ceil(v.min.y() / step) * step; y <= v.max.y(); y += step) {
    cv::line(img, t.toPoint(v.min.x(), y), t.toPoint(v.max.x(), y), style::kGrid, 1);
  }
}

// The base's floor grid under everything: its free floor lightly tinted, its obstacles dark.
void drawFloorGrid(cv::Mat& img, const MapTransform& t, const common::OccupancyGrid& g) {
  cv::Mat overlay = img.clone();
  const int px = std::max(1, static_cast<int>(std::ceil(t.scale() * g.resolution)));
  for (int j = 0; j < g.height; ++j) {
    for (int i = 0; i < g.width; ++i) {
      const bool occ = g.occupiedCell(i, j);
      if (!occ && !g.freeCell(i, j)) continue;
      const cv::Point p =
          t.toPoint(g.origin.x() + i * g.resolution, g.origin.y() + (j + 1) * g.resolution);
      cv::rectangle(overlay, cv::Rect(p.x, p.y, px, px),
                    occ ? style::kFloorOccupied : style::kFloorFree, cv::FILLED);
    }
  }
  cv::addWeighted(overlay, 0.45, img, 0.55, 0.0, img);
}

void drawPlan(cv::Mat& img, const MapTransform& t, const tether::plan_t& plan) {
  std::vector<cv::Point> path;
  for (const auto& w : plan.waypoints) path.push_back(t.toPoint(w.x, w.y));
  if (path.size() >= 2) cv::polylines(img, path, false, style::kPlanPath, 1, cv::LINE_AA);
  for (int i = 0; i < plan.num_waypoints; ++i) {
    const auto& w = plan.waypoints[i];
    const Vector2d p(w.x, w.y);
    for (double h : w.headings) {
      if (std::isfinite(h)) {
        cv::line(img, t.toPoint(p), t.toPoint(p + 0.12 * headingVector(h)), style::kWaypointPending,
                 1, cv::LINE_AA);
      }
    }
    if (i < plan.waypoints_done) {
      cv::circle(img, t.toPoint(p), 4, style::kWaypointDone, cv::FILLED, cv::LINE_AA);
    } else {
      cv::circle(img, t.toPoint(p), 4, style::kWaypointPending, 1, cv::LINE_AA);
    }
    if (i == plan.waypoints_done) {
      cv::circle(img, t.toPoint(p), 7, style::kWaypointCurrent, 2, cv::LINE_AA);
    }
  }
  for (int i = 0; i < plan.num_legs; ++i) {
    const Pose2 s = common::fromLcm(plan.base_stations[i]);
    drawTriangle(img, t, s, 0.18, style::kBaseStation, false);
    cv::putText(img, "S" + std::to_string(i + 1), t.toPoint(s.translation()) + cv::Point(8, 14),
                style::kFont, style::kFontScale, style::kBaseStation, 1, cv::LINE_AA);
  }
}

void drawScan(cv::Mat& img, const MapTransform& t, const ViewState& s) {
  bool matches = false;
  const tether::laser_scan_t* scan = s.currentScan(&matches);
  const auto base = s.basePose();
  if (!scan || !base) return;
  auto beamPoint = [&](int i) {
    const double a = scan->angle_min + i * static_cast<double>(scan->angle_increment);
    const double r = common::rangeFromMillimetres(scan->ranges_mm[i]);
    return base->pose.transformPoint({r * std::cos(a), r * std::sin(a)});
  };
  for (int i = 0; i < scan->num_ranges; ++i) {
    if (scan->ranges_mm[i] == 0) continue;  // no return
    const cv::Point p = t.toPoint(beamPoint(i));
    if (p.x >= 0 && p.y >= 0 && p.x < img.cols && p.y < img.rows) {
      cv::circle(img, p, 1, style::kLaser, cv::FILLED);
    }
  }
  if (matches && s.tracker()) {
    for (int i : s.tracker()->used_beams) {
      if (i < 0 || i >= scan->num_ranges || scan->ranges_mm[i] == 0) continue;
      cv::circle(img, t.toPoint(beamPoint(i)), 3, style::kLaserUsed, cv::FILLED, cv::LINE_AA);
    }
  }
}

}  // namespace

MapRenderer::MapRenderer(MapOptions options, std::shared_ptr<const sim::World> world)
    : options_(std::move(options)), world_(std::move(world)) {
  const int area_h = options_.height - kLegendHeight;
  if (options_.width < 100 || area_h < 100) {
    throw std::invalid_argument("map size " + std::to_string(options_.width) + "x" +
                                std::to_string(options_.height) + ": expected at least 100x" +
                                std::to_string(100 + kLegendHeight) + " px");
  }
  if (world_) {
    options_.base_radius_m = world_->base.radius;
    options_.explorer_radius_m = world_->explorer.radius;
  }
  if (options_.bounds) {
    transform_ = MapTransform::fit(*options_.bounds, options_.width, area_h);
    has_transform_ = true;
  } else if (world_) {
    const auto [lo, hi] = world_->bounds();
    const Vector2d size = hi - lo;
    if (!(size.x() > 0.0) || !(size.y() > 0.0)) {
      throw std::invalid_argument("world '" + world_->name + "' has empty bounds");
    }
    double scale = std::min((options_.width - 2.0 * kWorldMargin - 1.0) / size.x(),
                            (area_h - 2.0 * kWorldMargin - 1.0) / size.y());
    sim::MapTransform st = sim::mapTransformFor(*world_, scale, kWorldMargin);
    while (st.width > options_.width || st.height > area_h) {  // ceil() may overshoot by a pixel
      scale *= 0.995;
      st = sim::mapTransformFor(*world_, scale, kWorldMargin);
    }
    const int du = (options_.width - st.width) / 2, dv = (area_h - st.height) / 2;
    transform_ = MapTransform::fromParameters(scale, st.x_min, st.y_max, du + kWorldMargin,
                                              dv + kWorldMargin, options_.width, area_h);
    sim::MapStyle map_style;
    map_style.starts = false;  // start poses are history; the robots are drawn live
    const cv::Mat world_img = sim::drawTopDownMap(*world_, st, map_style);
    background_ = cv::Mat(area_h, options_.width, CV_8UC3, style::kBackground);
    world_img.copyTo(background_(cv::Rect(du, dv, st.width, st.height)));
    has_transform_ = true;
  }
}

MetricBounds MapRenderer::contentBounds(const ViewState& s, bool with_laser) {
  MetricBounds b;
  if (const auto& plan = s.plan()) {
    for (const auto& w : plan->waypoints) b.extend(Vector2d(w.x, w.y));
    for (const auto& st : plan->base_stations) b.extend(Vector2d(st.x, st.y));
  }
  for (const auto& kv : s.truthTracks()) {
    for (const auto& p : kv.second.points()) b.extend(p);
  }
  for (const auto& p : s.fusedTrack().points()) b.extend(p);
  for (const auto& p : s.odometryTrack().points()) b.extend(p);
  if (const auto base = s.basePose()) b.extend(base->pose.translation());
  if (const auto& tr = s.lastValidTracker())
    b.extend(Vector2d(tr->explorer_pose.x, tr->explorer_pose.y));
  for (const auto& c : s.captures()) b.extend(c.pose.translation());
  if (with_laser) {
    const tether::laser_scan_t* scan = s.currentScan();
    const auto base = s.basePose();
    if (scan && base) {
      for (int i = 0; i < scan->num_ranges; ++i) {
        const double r = common::rangeFromMillimetres(scan->ranges_mm[i]);
        if (r <= 0.0) continue;
        const double a = scan->angle_min + i * static_cast<double>(scan->angle_increment);
        b.extend(base->pose.transformPoint({r * std::cos(a), r * std::sin(a)}));
      }
    }
  }
  return b;
}

void MapRenderer::updateTransform(const ViewState& s) {
  if (options_.bounds || world_) return;
  const int area_h = options_.height - kLegendHeight;
  // Refit when something that matters (not a stray laser return) has left the view.
  bool refit = !has_transform_;
  if (!refit) {
    const MetricBounds key = contentBounds(s, false);
    // Refit before a robot's body and label reach the edge, not once its centre has left.
    const double inset = std::max(
        options_.margin_m, std::max(options_.base_radius_m, options_.explorer_radius_m) + 0.1);
    MetricBounds visible = transform_.visible();
    visible.min.array() += inset;
    visible.max.array() -= inset;
    refit = !key.empty && (!visible.contains(key.min) || !visible.contains(key.max));
  }
  if (!refit) return;
  MetricBounds content = contentBounds(s, true);
  if (content.empty) content.extend(Vector2d(0.0, 0.0));
  transform_ = MapTransform::fit(content.padded(2.0 * options_.margin_m, options_.min_size_m),
                                 options_.width, area_h);
  has_transform_ = true;
}

cv::Mat MapRenderer::render(const ViewState& s) {
  updateTransform(s);
  const MapTransform& t = transform_;
  const int area_h = options_.height - kLegendHeight;
  cv::Mat canvas(options_.height, options_.width, CV_8UC3, style::kBackground);
  cv::Mat img = canvas(cv::Rect(0, 0, options_.width, area_h));
  if (!background_.empty()) {
    background_.copyTo(img);
  } else {
    drawGrid(img, t);
  }

  if (s.floorGrid()) drawFloorGrid(img, t, *s.floorGrid());
  if (s.plan()) drawPlan(img, t, *s.plan());
  drawScan(img, t, s);

  drawTrack(img, t, s.odometryTrack(), style::kOdometry, 1);
  drawTrack(img, t, s.fusedTrack(), style::kExplorer, 1);
  for (const auto& kv : s.truthTracks()) drawTrack(img, t, kv.second, style::kTruth, 1);

  for (const auto& c : s.captures()) drawTriangle(img, t, c.pose, 0.08, style::kCapture, true);

  if (const auto& fix = s.visualFix()) {
    const Pose2 p = common::fromLcm(fix->pose);
    const cv::Scalar color = fix->accepted ? style::kVisualFix : style::kWaypointPending;
    const cv::Point c = t.toPoint(p.translation());
    cv::drawMarker(img, c, color, cv::MARKER_TILTED_CROSS, 10, 2, cv::LINE_AA);
    drawCovariance(img, t, p, common::covFromArray(fix->cov), options_.explorer_radius_m, color);
  }

  // The tracker's ray and fix (latest message only: an invalid one shows in the status panel).
  if (const auto& tr = s.tracker(); tr && tr->valid) {
    const Pose2 base = common::fromLcm(tr->base_pose), expl = common::fromLcm(tr->explorer_pose);
    cv::line(img, t.toPoint(base.translation()), t.toPoint(expl.translation()), style::kTrackerRay,
             2, cv::LINE_AA);
    drawCovariance(img, t, expl, common::covFromArray(tr->explorer_cov), options_.explorer_radius_m,
                   style::kTrackerFix);
  }

  if (const auto base = s.basePose(); base && base->source != "truth") {
    drawRobot(img, t, base->pose, options_.base_radius_m, style::kBase, true,
              base->source == "tracker" ? "base" : "base (plan)");
    drawCovariance(img, t, base->pose, base->cov, options_.base_radius_m, style::kBase);
  }
  if (const auto& tr = s.tracker(); tr && tr->valid) {
    cv::drawMarker(img, t.toPoint(tr->explorer_pose.x, tr->explorer_pose.y), style::kTrackerFix,
                   cv::MARKER_DIAMOND, 12, 2, cv::LINE_AA);
  }
  if (const auto& ep = s.explorerPose()) {
    const Pose2 odo = common::fromLcm(ep->odometry_pose);
    cv::circle(img, t.toPoint(odo.translation()), 4, style::kOdometry, 2, cv::LINE_AA);
    const Pose2 p = common::fromLcm(ep->pose);
    drawRobot(img, t, p, options_.explorer_radius_m, style::kExplorer, true, "explorer");
    drawCovariance(img, t, p, common::covFromArray(ep->cov), options_.explorer_radius_m,
                   style::kExplorer);
  }

  // Ground truth last: outlined (so the estimates under it stay visible), labelled below.
  for (const auto& kv : s.truth()) {
    const double r = kv.first == "base" ? options_.base_radius_m : options_.explorer_radius_m;
    drawRobot(img, t, kv.second, r, style::kTruth, false, "TRUTH " + kv.first, true);
  }

  // Scale bar, bottom right of the floor area.
  {
    const double len_m = t.scale() < 15.0 ? 5.0 : 1.0;
    const int len_px = static_cast<int>(std::lround(len_m * t.scale()));
    const cv::Point a(options_.width - 12 - len_px, area_h - 10),
        b(options_.width - 12, area_h - 10);
    cv::line(img, a, b, style::kText, 2);
    cv::putText(img, std::to_string(static_cast<int>(len_m)) + " m", a + cv::Point(0, -5),
                style::kFont, style::kFontScale, style::kText, 1, cv::LINE_AA);
  }
  drawLegend(canvas, !s.truth().empty());
  return canvas;
}

void MapRenderer::drawLegend(cv::Mat& canvas, bool truth) const {
  const int y0 = options_.height - kLegendHeight;
  cv::rectangle(canvas, cv::Rect(0, y0, options_.width, kLegendHeight), style::kPanel, cv::FILLED);
  struct Entry {
    const char* text;
    cv::Scalar color;
    int kind;  // 0 filled dot, 1 line, 2 ring
  };
  std::vector<Entry> entries = {
      {"explorer (fused, 2 sigma)", style::kExplorer, 0},
      {"base (estimated)", style::kBase, 0},
      {"odometry only", style::kOdometry, 1},
      {"tracker ray / fix", style::kTrackerRay, 1},
      {"laser / used beams", style::kLaserUsed, 0},
      {"waypoint done", style::kWaypointDone, 0},
      {"waypoint pending", style::kWaypointPending, 2},
      {"capture", style::kCapture, 0},
  };
  if (truth) entries.push_back({"GROUND TRUTH (TRUTH)", style::kTruth, 1});
  int x = 8, y = y0 + 13;
  for (const auto& e : entries) {
    const int w = cv::getTextSize(e.text, style::kFont, style::kFontScale, 1, nullptr).width + 30;
    if (x + w > options_.width) {
      x = 8;
      y += 16;
    }
    const cv::Point mark(x + 6, y - 4);
    if (e.kind == 0) cv::circle(canvas, mark, 4, e.color, cv::FILLED, cv::LINE_AA);
    if (e.kind == 1) cv::line(canvas, mark - cv::Point(6, 0), mark + cv::Point(6, 0), e.color, 2);
    if (e.kind == 2) cv::circle(canvas, mark, 4, e.color, 1, cv::LINE_AA);
    cv::putText(canvas, e.text, cv::Point(x + 16, y), style::kFont, style::kFontScale, style::kText,
                1, cv::LINE_AA);
    x += w;
  }
}

}  // namespace tether::viewer
