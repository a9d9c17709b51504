# Single-image Bayesian pose estimation with a learned map (paper §1.6): landmark matching, the
# pose posterior, the localizer and its parameters. Library tether_localization (no LCM) and the
# tether-localize program (--method features: the structure-based peer of features/).
find_package(OpenMP)
tether_library(localization
  SOURCES landmark_matcher.cpp landmark_twins.cpp image_texture.cpp localizer_params.cpp
          localizer_params_reader.cpp pose_posterior.cpp localizer_group.cpp localizer_search.cpp
          localizer_candidates.cpp localizer_optimiser.cpp localizer_verification.cpp
          localizer_refiners.cpp localizer_acceptance.cpp map_localizer.cpp sighting_overlay.cpp
          same_place_views.cpp
  DEPS tether_landmarks tether_common)
if(OpenMP_CXX_FOUND)
  target_link_libraries(tether_localization PUBLIC OpenMP::OpenMP_CXX)
endif()

tether_program(tether-localize SOURCES localize_main.cpp
  ${TETHER_SOURCE_DIR}/features/localize_with_features.cpp
  DEPS tether_localization tether_features tether_common tether_lcmtypes CLI11::CLI11
    nlohmann_json::nlohmann_json)
