#include "planner/plan_json.h"

#include <fstream>
#include <stdexcept>

namespace tether::planner {

using nlohmann::json;

json planToJson(const Plan& plan) {
  json legs = json::array();
  for (const auto& l : plan.legs) {
    json wps = json::array();
    for (const auto& w : l.waypoints) {
      wps.push_back(
          {{"id", w.id}, {"x", w.position.x()}, {"y", w.position.y()}, {"headings", w.headings}});
    }
    legs.push_back({{"room", l.room},
                    {"base_station", {l.base_station.x, l.base_station.y, l.base_station.theta}},
                    {"waypoints", wps}});
  }
  json dropped = json::array();
  for (const auto& d : plan.dropped) {
    dropped.push_back(
        {{"leg", d.leg}, {"x", d.position.x()}, {"y", d.position.y()}, {"reason", d.reason}});
  }
  return {{"format", "tether-plan-1"}, {"world", plan.world}, {"spacing", plan.spacing},
          {"headings", plan.headings}, {"legs", legs},        {"dropped", dropped}};
}

namespace {

const json& field(const json& j, const char* key, const std::string& where) {
  if (!j.is_object() || !j.contains(key)) {
    throw std::runtime_error(where + ": missing field '" + key + "'");
  }
  return j.at(key);
}

double number(const json& j, const char* key, const std::string& where) {
  const json& v = field(j, key, where);
  if (!v.is_number()) {
    throw std::runtime_error(where + "." + key + ": expected a number, got " + v.dump());
  }
  return v.get<double>();
}

}  // namespace

Plan planFromJson(const json& j, const std::string& source) {
  const json& fmt = field(j, "format", source);
  if (fmt != "tether-plan-1") {
    throw std::runtime_error(source + ".format: expected \"tether-plan-1\", got " + fmt.dump());
  }
  Plan p;
  p.world = field(j, "world", source).get<std::string>();
  p.spacing = number(j, "spacing", source);
  p.headings = static_cast<int>(number(j, "headings", source));
  const json& legs = field(j, "legs", source);
  if (!legs.is_array()) throw std::runtime_error(source + ".legs: expected an array");
  for (size_t k = 0; k < legs.size(); ++k) {
    const std::string where = source + ".legs[" + std::to_string(k) + "]";
    Leg leg;
    leg.room = field(legs[k], "room", where).get<std::string>();
    const json& bs = field(legs[k], "base_station", where);
    if (!bs.is_array() || bs.size() != 3 || !bs[0].is_number() || !bs[1].is_number() ||
        !bs[2].is_number()) {
      throw std::runtime_error(where + ".base_station: expected [x, y, theta], got " + bs.dump());
    }
    leg.base_station = common::Pose2(bs[0].get<double>(), bs[1].get<double>(), bs[2].get<double>());
    const json& wps = field(legs[k], "waypoints", where);
    if (!wps.is_array()) throw std::runtime_error(where + ".waypoints: expected an array");
    for (size_t m = 0; m < wps.size(); ++m) {
      const std::string w_where = where + ".waypoints[" + std::to_string(m) + "]";
      Waypoint w;
      w.id = static_cast<int>(number(wps[m], "id", w_where));
      w.leg = static_cast<int>(k);
      w.position = {number(wps[m], "x", w_where), number(wps[m], "y", w_where)};
      const json& h = field(wps[m], "headings", w_where);
      if (!h.is_array()) throw std::runtime_error(w_where + ".headings: expected an array");
      for (const auto& a : h) {
        if (!a.is_number()) {
          throw std::runtime_error(w_where + ".headings: expected numbers, got " + a.dump());
        }
        w.headings.push_back(a.get<double>());
      }
      leg.waypoints.push_back(std::move(w));
    }
    p.legs.push_back(std::move(leg));
  }
  if (j.contains("dropped")) {
    for (const auto& d : j.at("dropped")) {
      p.dropped.push_back(
          {static_cast<int>(number(d, "leg", source + ".dropped")),
           {number(d, "x", source + ".dropped"), number(d, "y", source + ".dropped")},
           field(d, "reason", source + ".dropped").get<std::string>()});
    }
  }
  return p;
}

void savePlan(const Plan& plan, const std::string& path) {
  const std::string tmp = path + ".tmp";
  {
    std::ofstream f(tmp);
    if (!f) throw std::runtime_error(path + ": cannot write");
    f << planToJson(plan).dump(2) << "\n";
    if (!f) throw std::runtime_error(path + ": write failed");
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    throw std::runtime_error(path + ": cannot rename " + tmp);
  }
}

Plan loadPlan(const std::string& path) {
  std::ifstream f(path);
  if (!f) throw std::runtime_error(path + ": cannot open");
  json j;
  try {
    f >> j;
  } catch (const json::exception& e) {
    throw std::runtime_error(path + ": not JSON (" + e.what() + ")");
  }
  return planFromJson(j, path);
}

}  // namespace tether::planner
