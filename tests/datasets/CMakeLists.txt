tether_test(test_mrclam
  SOURCES test_mrclam_reader.cpp
  DEPS tether_datasets)
tether_test(test_mrclam_realdata
  SOURCES test_mrclam_realdata.cpp
  DEPS tether_datasets tether_lcmtypes
  LABELS realdata)
add_dependencies(test_mrclam_realdata tether-mrclam)
# The CARMEN reader's test (it needs the tracker library for its false-detection check).
tether_test(test_carmen_log
  SOURCES test_carmen_log.cpp
  DEPS tether_datasets tether_tracker
  LABELS realdata)
tether_test(test_scan_statistics
  SOURCES test_scan_statistics.cpp
  DEPS tether_datasets)
tether_test(test_scan_statistics_realdata
  SOURCES test_scan_statistics_realdata.cpp
  DEPS tether_datasets nlohmann_json::nlohmann_json
  LABELS realdata)
