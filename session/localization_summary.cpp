#include "session/localization_summary.h"

namespace tether::session {

LocalizationSummary summarizeLocalization(const SessionLog& log,
                                          const std::vector<WalkStopRow>& rows) {
  const TrueTrack track = measureTrack(log);
  LocalizationSummary s;
  s.sim_s = track.sim_s;
  s.distance_m = track.distance_m;
  s.rotation_rad = track.rotation_rad;
  if (log.last_status.count("explorer")) s.steps_planned = log.last_status.at("explorer").total;
  for (const char* o :
       {"used", "gated", "rejected_by_localizer", "timed_out", "no_image", "invalid"})
    s.fixes[o] = 0;

  for (const WalkStopRow& r : rows) {
    LocalizationStop st;
    st.step = r.step;
    st.utime = r.utime;
    st.distance_m = track.distanceAt(r.utime);
    st.truth = poseAt(log.truth_explorer, r.utime);
    st.fused = r.fused;
    st.odometry = r.odometry;
    st.fix = r.fix;
    st.outcome = r.outcome;
    st.reached = r.reached;
    st.views = r.views;
    s.views += r.views;
    if (r.views > 1) ++s.stops_looked_again;
    st.fused_error = positionError(r.fused, st.truth);
    st.odometry_error = positionError(r.odometry, st.truth);
    s.fused.add(st.fused_error);
    s.odometry.add(st.odometry_error);
    s.fused_heading_deg.add(headingErrorDeg(r.fused, st.truth));
    s.odometry_heading_deg.add(headingErrorDeg(r.odometry, st.truth));
    if (r.fix)
      (r.outcome == "used" ? s.fix_used : s.fix_not_used).add(positionError(*r.fix, st.truth));
    ++s.fixes[r.outcome];
    if (!r.reached) ++s.steps_blocked;
    s.stops.push_back(st);
  }
  for (RunningErrorStats* e : {&s.fused, &s.odometry, &s.fused_heading_deg, &s.odometry_heading_deg,
                               &s.fix_used, &s.fix_not_used})
    e->finish();
  return s;
}

nlohmann::json toJson(const LocalizationSummary& s) {
  nlohmann::json j;
  j["mode"] = "single_robot";
  j["sim_s"] = s.sim_s;
  j["distance_m"] = s.distance_m;
  j["rotation_rad"] = s.rotation_rad;
  j["steps"] = {{"done", static_cast<int>(s.stops.size())},
                {"planned", s.steps_planned},
                {"blocked", s.steps_blocked}};
  j["fixes"] = s.fixes;
  j["views"] = {{"total", s.views}, {"stops_looked_again", s.stops_looked_again}};
  j["stop_error"] = {{"fused_cm", s.fused.json(100.0)},
                     {"odometry_cm", s.odometry.json(100.0)},
                     {"fused_heading_deg", s.fused_heading_deg.json(1.0)},
                     {"odometry_heading_deg", s.odometry_heading_deg.json(1.0)}};
  j["fix_error"] = {{"used_cm", s.fix_used.json(100.0)},
                    {"not_used_cm", s.fix_not_used.json(100.0)}};
  nlohmann::json stops = nlohmann::json::array();
  for (const LocalizationStop& st : s.stops) {
    stops.push_back({{"step", st.step},
                     {"utime", st.utime},
                     {"fix", st.outcome},
                     {"views", st.views},
                     {"fused_cm", 100 * st.fused_error},
                     {"odometry_cm", 100 * st.odometry_error}});
  }
  j["stops"] = stops;
  return j;
}

}  // namespace tether::session
