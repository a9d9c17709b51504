#pragma once
// A Plan as JSON (the plan file of tether-plan, and what the explorer reads):
// {"format": "tether-plan-1", "world": W, "spacing": d, "headings": 1|4,
//  "legs": [{"room": R, "base_station": [x, y, theta],
//            "waypoints": [{"id": i, "x": x, "y": y, "headings": [rad...]}, ...]}, ...],
//  "dropped": [{"leg": k, "x": x, "y": y, "reason": why}, ...]}
// Via-points have an empty "headings". The LCM plan_t form (base_stations[], waypoints[] with
// leg indices) maps one to one: legs[k].base_station -> base_stations[k], every waypoint ->
// waypoint_t{id, leg = k, x, y, headings}; the conversion lives with the process that publishes.

#include <nlohmann/json.hpp>
#include <string>

#include "planner/coverage_plan.h"

namespace tether::planner {

nlohmann::json planToJson(const Plan& plan);
// Throws std::runtime_error naming the field and value on malformed input; `source` (e.g. the
// file name) prefixes the message.
Plan planFromJson(const nlohmann::json& j, const std::string& source = "plan");

void savePlan(const Plan& plan, const std::string& path);
Plan loadPlan(const std::string& path);

}  // namespace tether::planner
