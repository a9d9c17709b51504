# Single-image Bayesian pose estimation with a learned map (issue 8): included by
# landmarks/CMakeLists.txt. Library code joins tether_landmarks; the program is tether-localize.
target_sources(tether_landmarks PRIVATE
  ${CMAKE_CURRENT_LIST_DIR}/landmark_predictor.cpp
  ${CMAKE_CURRENT_LIST_DIR}/landmark_matcher.cpp
  ${CMAKE_CURRENT_LIST_DIR}/landmark_twins.cpp
  ${CMAKE_CURRENT_LIST_DIR}/image_texture.cpp
  ${CMAKE_CURRENT_LIST_DIR}/localizer_params.cpp
  ${CMAKE_CURRENT_LIST_DIR}/localizer_params_reader.cpp
  ${CMAKE_CURRENT_LIST_DIR}/pose_posterior.cpp
  ${CMAKE_CURRENT_LIST_DIR}/localizer_group.cpp
  ${CMAKE_CURRENT_LIST_DIR}/localizer_search.cpp
  ${CMAKE_CURRENT_LIST_DIR}/localizer_candidates.cpp
  ${CMAKE_CURRENT_LIST_DIR}/localizer_optimiser.cpp
  ${CMAKE_CURRENT_LIST_DIR}/localizer_verification.cpp
  ${CMAKE_CURRENT_LIST_DIR}/localizer_refiners.cpp
  ${CMAKE_CURRENT_LIST_DIR}/localizer_acceptance.cpp
  ${CMAKE_CURRENT_LIST_DIR}/map_localizer.cpp
  ${CMAKE_CURRENT_LIST_DIR}/sighting_overlay.cpp
  ${CMAKE_CURRENT_LIST_DIR}/same_place_views.cpp)

if(EXISTS ${CMAKE_CURRENT_LIST_DIR}/localize_main.cpp)
  # --method features: the structure-based peer (features/, issue 28).
  tether_program(tether-localize SOURCES ${CMAKE_CURRENT_LIST_DIR}/localize_main.cpp
    ${TETHER_SOURCE_DIR}/features/localize_with_features.cpp
    DEPS tether_landmarks tether_features tether_common tether_lcmtypes CLI11::CLI11
      nlohmann_json::nlohmann_json)
endif()
