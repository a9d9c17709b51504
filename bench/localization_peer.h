#pragma once
// The structure-based peer (features/) in `tether-bench localization`: its map built from the
// suite's training images, its time per image (CPU of the calling thread) and accuracy on the
// suite's north views, beside tether's figures.

#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <vector>

#include "common/pose2.h"
#include "learning/training_set.h"

namespace tether::bench {

struct PeerTestView {
  common::Pose2 truth;
  cv::Mat image;
};

// `thread_ms` measures the calling thread's CPU time in ms. When the training set was undistorted
// (set.calibration), each view is undistorted the same way before it is localized.
nlohmann::json peerLocalization(const learning::TrainingSet& set,
                                const landmarks::CameraInfo& camera,
                                const std::vector<PeerTestView>& views, double (*thread_ms)());

}  // namespace tether::bench
