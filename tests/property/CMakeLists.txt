tether_test(test_property
  SOURCES test_gp_field.cpp test_reading_pairing.cpp test_field_grid_file.cpp
  DEPS tether_property
  LABELS unit TIMEOUT 120)
