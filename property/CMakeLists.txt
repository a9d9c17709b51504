# Maps of a spatial property (a scalar field) from readings at tethered poses (library
# tether_property, free of LCM) and the tether-map-property program that reads them from a log.
tether_library(property
  SOURCES gp_field.cpp reading_pairing.cpp field_grid.cpp field_grid_file.cpp field_plot.cpp
  DEPS tether_common Eigen3::Eigen ${OpenCV_LIBS})

tether_program(tether-map-property SOURCES tether_map_property_main.cpp
  DEPS tether_property tether_common CLI11::CLI11 nlohmann_json::nlohmann_json)
