#include "explorer_robot/mapping_node.h"

#include <algorithm>
#include <cmath>
#include <memory>

#include "common/angle.h"
#include "planner/grid_floor.h"

namespace tether::explorer_robot {

using common::Pose2;
using Eigen::Vector2d;

namespace {
constexpr double kResumeHeadingTol = 0.17;  // rad: a stored capture at this heading counts
}  // namespace

MappingNode::MappingNode(MappingNodeParams params, std::vector<CaptureRecord> stored,
                         std::optional<common::OccupancyGrid> floor_plan)
    : p_(std::move(params)),
      mission_({}, p_.mission, p_.controller),
      ekf_(p_.ekf),
      stored_(std::move(stored)),
      floor_plan_(std::move(floor_plan)) {
  for (const auto& r : stored_) next_id_ = std::max(next_id_, r.waypoint_id + 1);
}

bool MappingNode::onOdometry(int64_t utime, const Pose2& odom) {
  if (utime <= latest_odom_utime_) return false;
  latest_odom_ = odom;
  latest_odom_utime_ = utime;
  if (!first_odom_) first_odom_ = odom;
  if (ekf_.initialized() && !ekf_.addOdometry(utime, odom)) {
    ++counters_["odometry_rejected"];
    return false;
  }
  return true;
}

void MappingNode::onTracker(int64_t utime, const common::PoseWithCovariance& z) {
  // The filter starts from the first fix, so that a restarted explorer picks up wherever it
  // stands; it needs an odometry reference first.
  if (!ekf_.initialized()) {
    if (!latest_odom_) return;
    ekf_.initialize(utime, z.pose, z.cov, *latest_odom_);
  } else {
    const auto r = ekf_.updatePose(utime, z);
    if (!r.accepted()) {
      ++counters_[r.status == fusion::UpdateResult::Status::kRejected ? "fixes_gated"
                                                                      : "fixes_unused"];
      return;
    }
  }
  last_fix_utime_ = utime;
  last_fixed_pose_ = ekf_.pose();
  last_fix_ = z;
}

void MappingNode::onBase(const common::BaseAnnouncement& a) {
  if (base_ && a.utime < base_->utime) return;  // an old datagram
  base_ = a;
}

void MappingNode::onFloorGrid(const common::StationGrid& g) {
  if (grid_ && g.version < grid_->version && g.station <= grid_->station) return;
  grid_ = g;
}

std::optional<Pose2> MappingNode::odometryPose() const {
  if (!first_odom_) return std::nullopt;
  return p_.odometry_start.value_or(p_.start).compose(first_odom_->between(*latest_odom_));
}

bool MappingNode::wantsImage(int64_t request_id) const {
  return first_request_ >= 0 && request_id >= first_request_ && request_id < next_request_;
}

CaptureRecord MappingNode::captureRecord(int64_t utime) const {
  CaptureRecord rec;
  rec.utime = utime;
  rec.leg = pending_capture_.leg;
  rec.waypoint_id = pending_capture_.waypoint_id;
  rec.heading_id = pending_capture_.heading_id;
  rec.fused = ekf_.pose();
  rec.fused_cov = ekf_.covariance();
  rec.odometry = odometryPose().value_or(p_.odometry_start.value_or(p_.start));
  rec.tracker_valid = last_fix_.has_value();
  if (last_fix_) rec.tracker = last_fix_->pose;
  return rec;
}

void MappingNode::captureStored() {
  first_request_ = -1;
  ++counters_["captures"];
  mission_.captureStored();
}

std::optional<common::OccupancyGrid> MappingNode::floorFor(int station) const {
  if (floor_plan_) return floor_plan_;
  if (grid_ && grid_->station == station) {
    if (p_.resume_floor && station == resumed_leg_)
      return grid_->grid.withPriorFree(*p_.resume_floor);
    return grid_->grid;
  }
  return std::nullopt;
}

planner::FloorMap MappingNode::floorMap(const common::OccupancyGrid& grid) const {
  planner::FloorMap m;
  m.name = floor_plan_ ? "floor plan" : "base laser";
  m.grid = std::make_shared<planner::GridFloor>(grid);
  return m;
}

bool MappingNode::covered(const Vector2d& q) const {
  const double half = 0.5 * p_.coverage.spacing + 1e-9;
  return std::any_of(covered_.begin(), covered_.end(),
                     [&](const Vector2d& c) { return (c - q).cwiseAbs().maxCoeff() <= half; });
}

void MappingNode::markStoredCaptures(const std::vector<MissionWaypoint>& wps) {
  const double half = 0.5 * p_.coverage.spacing;
  for (const auto& w : wps) {
    for (std::size_t h = 0; h < w.headings.size(); ++h) {
      const bool taken = std::any_of(stored_.begin(), stored_.end(), [&](const CaptureRecord& r) {
        return std::max(std::abs(r.fused.x - w.x), std::abs(r.fused.y - w.y)) <= half &&
               std::abs(common::angleDiff(r.fused.theta, w.headings[h])) <= kResumeHeadingTol;
      });
      if (taken) mission_.markDone(w.id, static_cast<int>(h));
    }
  }
}

int MappingNode::planLeg(int leg, const Pose2& station_pose, const common::Polygon2& area,
                         int64_t now) {
  const auto grid = floorFor(leg);
  if (!grid) return 0;
  const planner::FloorMap map = floorMap(*grid);
  planner::LegSpec spec;
  spec.index = leg;
  spec.name = "leg " + std::to_string(leg);
  spec.base_station = station_pose;
  spec.area = area;
  spec.excluded = [this](const Vector2d& q) { return covered(q); };
  spec.start = ekf_.initialized() ? ekf_.pose().translation() : p_.start.translation();
  spec.first_id = next_id_;
  std::vector<planner::DroppedWaypoint> dropped;
  const planner::Leg planned = planner::planLeg(map, spec, p_.coverage, &dropped);
  counters_["waypoints_dropped"] += static_cast<int64_t>(dropped.size());
  std::vector<MissionWaypoint> wps;
  int captures = 0;
  for (const auto& w : planned.waypoints) {
    wps.push_back({w.id, leg, w.position.x(), w.position.y(), w.headings, false});
    if (w.isCapture()) {
      covered_.push_back(w.position);
      ++captures;
    }
  }
  // A leg of no capture at all still needs no via-points.
  if (captures == 0) return 0;
  next_id_ = wps.back().id + 1;
  markStoredCaptures(wps);
  mission_.append(wps, now);
  planned_grid_version_ = grid_ ? grid_->version : -1;
  plan_changed_ = true;
  return captures;
}

bool MappingNode::requestDue(int64_t now) {
  if ((now - last_request_utime_) * 1e-6 < p_.request_period) return false;
  last_request_utime_ = now;
  return true;
}

void MappingNode::advanceLegs(int64_t now, MappingOutputs& out) {
  const bool base_tracking = base_ && base_->state == common::BaseState::kTracking;
  // At its station, whether or not it sees the explorer this moment.
  const bool base_at_station = base_tracking || (base_ && base_->state == common::BaseState::kLost);
  switch (phase_) {
    case Phase::kNoLeg:
      // The first leg: from the station the base tracks from, once the floor there is known.
      if (base_tracking && ekf_.initialized() && floorFor(base_->station)) {
        leg_ = base_->station;
        if (!stored_.empty()) resumed_leg_ = leg_;
        // Resumed: the floor of earlier legs is covered, and so are this leg's places whose
        // every heading was taken.
        for (const auto& r : stored_) {
          int here = 0;
          for (const auto& o : stored_)
            here += (o.fused.translation() - r.fused.translation()).norm() <=
                    0.25 * p_.coverage.spacing;
          if (r.leg < leg_ || here >= p_.coverage.headings)
            covered_.push_back(r.fused.translation());
        }
        stations_.push_back(base_->pose);
        planLeg(leg_, base_->pose, base_->area, now);
        passes_ = 0;
        phase_ = Phase::kMapping;
      }
      break;
    case Phase::kMapping:
      if (!mission_.waitingForPlan()) break;
      // Floor the explorer hid from the laser when the leg was planned: plan it once more.
      if (!floor_plan_ && passes_ < p_.completion_passes && grid_ && grid_->station == leg_ &&
          grid_->version != planned_grid_version_) {
        ++passes_;
        if (planLeg(leg_, stations_.back(), base_ ? base_->area : common::Polygon2{}, now) > 0) {
          ++counters_["completion_passes"];
          break;
        }
      }
      phase_ = Phase::kLegDone;
      last_request_utime_ = 0;
      [[fallthrough]];
    case Phase::kLegDone:
      if (base_at_station && base_->station == leg_ &&
          base_->next_station != common::BaseAnnouncement::kNextUnknown) {
        if (base_->next_station == common::BaseAnnouncement::kNoMore) {
          mission_.finish(now);
          phase_ = Phase::kFinished;
          break;
        }
        next_ = *base_;
        const auto grid = floorFor(leg_);
        std::optional<std::vector<Vector2d>> way;
        if (grid) {
          way = planner::planTransfer(floorMap(*grid), base_->pose, next_.next_pose,
                                      next_.next_area, ekf_.pose().translation(), p_.coverage);
        }
        std::vector<MissionWaypoint> wps;
        if (way) {
          for (const Vector2d& v : *way) wps.push_back({next_id_++, leg_, v.x(), v.y(), {}, false});
          wps.back().goal = true;
        } else {
          ++counters_["transfers_not_found"];
        }
        mission_.append(wps, now);
        plan_changed_ = true;
        phase_ = Phase::kTransfer;
      } else if (requestDue(now)) {
        out.request =
            common::ExplorerRequest{now, common::ExplorerRequest::Kind::kLegDone, leg_, {}};
      }
      break;
    case Phase::kTransfer:
      if (!mission_.waitingForPlan()) break;
      phase_ = Phase::kAwaitingBase;
      last_request_utime_ = 0;
      [[fallthrough]];
    case Phase::kAwaitingBase: {
      const int next = next_.next_station;
      if (base_tracking && base_->station == next && floorFor(next)) {
        leg_ = next;
        stations_.push_back(base_->pose);
        passes_ = 0;
        phase_ = Phase::kMapping;
        // A leg with nothing left to capture ends at once (its floor was covered before).
        planLeg(leg_, base_->pose, base_->area, now);
      } else if (!(base_ && base_->station == next) && requestDue(now)) {
        out.request = common::ExplorerRequest{now, common::ExplorerRequest::Kind::kMoveTo, next,
                                              next_.next_pose};
      }
      break;
    }
    case Phase::kFinished:
      break;
  }
}

MappingOutputs MappingNode::step(int64_t now) {
  MissionInputs in;
  in.utime = now;
  in.pose = ekf_.initialized() ? ekf_.pose() : p_.start;
  in.last_fix_utime = last_fix_utime_;
  in.last_fixed_pose = last_fixed_pose_;
  const bool tracking = base_ && base_->state == common::BaseState::kTracking;
  in.base_station = base_ ? base_->station : -1;
  in.base_tracking = tracking;
  const MissionOutputs m = mission_.step(in);
  MappingOutputs out;
  out.cmd = m.cmd;
  if (m.request_capture) {
    if (first_request_ < 0) first_request_ = next_request_;
    pending_capture_ = m;
    out.image_request = next_request_++;
  }
  advanceLegs(now, out);
  out.plan_changed = plan_changed_;
  plan_changed_ = false;
  return out;
}

std::string MappingNode::phaseName() const {
  switch (phase_) {
    case Phase::kNoLeg:
      return "waiting_for_floor";
    case Phase::kMapping:
      return "mapping";
    case Phase::kLegDone:
      return "leg_done";
    case Phase::kTransfer:
      return "transfer";
    case Phase::kAwaitingBase:
      return "awaiting_base";
    case Phase::kFinished:
      return "finished";
  }
  return "unknown";
}

}  // namespace tether::explorer_robot
