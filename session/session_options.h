#pragma once
// What a tether-session run was asked for: every option of the command line. A mapping session
// keeps them in its directory (kOptionsFile) so that `--resume DIR` continues it with nothing
// else given: the world, the plan, the profile and the faults as they were.

#include <nlohmann/json.hpp>
#include <string>

namespace tether::session {

struct SessionOptions {
  std::string world_name = "tiny", tracker = "laser", out_dir, map_file;
  double spacing = 0.4, speed = 20.0, stall_s = 60.0, max_sim_s = 0.0;
  int headings = 1, walk_steps = 20;
  unsigned seed = 1;
  bool force = false, view = false, report_only = false, single_robot = false;
  bool map_views = false;
  int max_views = 4;
  std::string localize_params;
  bool roam = false;
  std::string stations = "site", floor_plan;
  std::string profile = "realistic";
  std::string sensors_off;
  bool free_clocks = false;
  std::string faults_file;
  double flood_hz = 0.0;
  std::string auth_key;
  double reserve_mb = 50.0;
  std::string resume_dir;  // --resume: the session to continue (its options from its file)
};

NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE_WITH_DEFAULT(SessionOptions, world_name, tracker, out_dir,
                                                map_file, spacing, speed, stall_s, max_sim_s,
                                                headings, walk_steps, seed, single_robot, map_views,
                                                max_views, localize_params, roam, stations,
                                                floor_plan, profile, sensors_off, free_clocks,
                                                faults_file, flood_hz, auth_key, reserve_mb)

// The session directory's record of its options.
constexpr const char* kOptionsFile = "session_options.json";

// Writes `o` into DIR/kOptionsFile, its file names made absolute (a resumed session may be
// started from another directory). Throws std::runtime_error naming the file if it cannot.
void saveSessionOptions(const SessionOptions& o, const std::string& dir);

// The options DIR's session started with. Throws std::runtime_error naming the file, and the
// field when one has the wrong type.
SessionOptions loadSessionOptions(const std::string& dir);

}  // namespace tether::session
