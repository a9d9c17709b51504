# Whole sessions: several processes each, so they run one at a time.
tether_test(test_session SERIAL SOURCES test_session.cpp session_runs.cpp
  DEPS tether_explorer_lib tether_session_lib nlohmann_json::nlohmann_json)
add_dependencies(test_session tether-session tether-sim tether-base tether-explorer)
tether_test(test_replay SERIAL SOURCES test_replay.cpp DEPS tether_common)
# Three hosts in network namespaces (root; skipped elsewhere, but not in CI).
tether_test(test_three_hosts SERIAL SOURCES test_three_hosts.cpp session_runs.cpp
  DEPS tether_session_lib tether_planner nlohmann_json::nlohmann_json LABELS process)
add_dependencies(test_three_hosts tether-session tether-sim tether-base tether-explorer)
add_dependencies(test_replay tether-base)
# The log-completeness repair, read back with tether-learn's own readers.
tether_test(test_capture_log_repair
  SOURCES test_capture_log_repair.cpp ${TETHER_SOURCE_DIR}/learning/capture_log_reader.cpp
  DEPS tether_session_lib tether_learning tether_localization)
# Sessions over a lossy radio link (tether-relay between the robots and the simulator).
tether_test(test_session_faults SERIAL SOURCES test_session_faults.cpp session_runs.cpp
  DEPS tether_session_lib tether_lcmtypes nlohmann_json::nlohmann_json)
add_dependencies(test_session_faults tether-session tether-sim tether-base tether-explorer
                 tether-relay tether-learn)
tether_test(test_session_localization_summary SOURCES test_session_localization_summary.cpp
  DEPS tether_session_lib tether_explorer_walk)
# A single-robot session on a map learned by the explorer tests' fixture.
tether_test(test_session_single_robot SERIAL LABELS slow
  SOURCES test_session_single_robot.cpp session_runs.cpp
          ${CMAKE_CURRENT_SOURCE_DIR}/../explorer_robot/tiny_map_fixture.cpp
  DEPS tether_learning tether_localization tether_planner_world tether_sim tether_session_lib
       nlohmann_json::nlohmann_json)
add_dependencies(test_session_single_robot tether-session tether-sim tether-explorer
                 tether-localize)
# The flooder test: a hostile host (tether-flood) on a tiny session's bus.
tether_test(test_session_flood SERIAL TIMEOUT 300 SOURCES test_session_flood.cpp session_runs.cpp
  DEPS tether_session_lib nlohmann_json::nlohmann_json)
add_dependencies(test_session_flood tether-session tether-sim tether-base tether-explorer
                 tether-flood)
# The disk-full stop and the resume once there is room.
tether_test(test_session_disk_full SERIAL TIMEOUT 600
  SOURCES test_session_disk_full.cpp session_runs.cpp
  DEPS tether_explorer_lib tether_session_lib nlohmann_json::nlohmann_json)
add_dependencies(test_session_disk_full tether-session tether-sim tether-base tether-explorer)
# Crashes and resume: kill -9 of the explorer and of the launcher, then --resume.
tether_test(test_session_resume SERIAL TIMEOUT 600
  SOURCES test_session_resume.cpp session_runs.cpp
  DEPS tether_explorer_lib tether_session_lib nlohmann_json::nlohmann_json)
add_dependencies(test_session_resume tether-session tether-sim tether-base tether-explorer)
