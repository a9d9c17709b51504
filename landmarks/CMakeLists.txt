# The landmark map model (paper §1.5): what a landmark is (attention operator, templates, RBF
# appearance models), how the map predicts it at a pose, and the map file. Library
# tether_landmarks, no LCM; learning/ builds maps, localization/ uses them.
tether_library(landmarks
  SOURCES attention.cpp heading_warp.cpp rbf_model.cpp landmark_map.cpp landmark_predictor.cpp
          map_file.cpp map_area.cpp tracking_params.cpp
  DEPS tether_common Eigen3::Eigen ${OpenCV_LIBS} tether_nlopt nlohmann_json::nlohmann_json)
