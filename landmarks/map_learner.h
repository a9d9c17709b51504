#pragma once
// The learning stage (paper §1.5, Fig. 1.4): per heading group, attention on every image, tracking
// of the bootstrap image's candidates over the pose space, an RBF model per tracked landmark with
// hyper-parameters chosen by leave-one-out error, and the selection of the useful landmarks by
// their LOO covariance C.
//
// Pose for the kernel: (x, y) in metres. Within a heading group theta is nearly constant, but not
// exactly (tracker noise, the explorer's heading control): every observation is first turned to
// the group's reference heading with the pinhole rotation (heading_warp.h), so the model holds
// (u, v) at that heading as a function of (x, y) only, and LandmarkModel::predict re-applies the
// turn for any theta — an exact, analytic theta dependence that needs no training data spread in
// theta. Set derotate = false to learn raw (u, v) (e.g. when the intrinsics are unknown).

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "landmarks/attention.h"
#include "landmarks/landmark_map.h"
#include "landmarks/landmark_tracker.h"
#include "landmarks/rbf_model.h"
#include "landmarks/training_set.h"

namespace tether::landmarks {

struct LearnParams {
  AttentionParams attention;
  TrackingParams tracking;
  HyperSearchParams hyper;
  int min_observations = 15;     // drop landmarks matched in fewer images
  double max_cv_rms_px = 4.0;    // drop landmarks with sqrt(trace C) above this (px)
  double outlier_sigmas = 4.0;   // LOO residuals beyond this many robust sigmas ...
  double outlier_min_px = 3.0;   // ... and beyond this many px are mismatches: removed, refit
  double duplicate_px = 2.0;     // two tracks this close in most shared images are one landmark
  int max_templates = 12;        // stored per landmark, spread over the pose space
  bool derotate = true;          // see above
  uint64_t seed = 1;             // the hyper-parameter search's subsets derive from it

  void validate() const;
};

struct LandmarkDiagnostics {
  int id = -1;
  int track_length = 0;  // matches found by tracking
  int outliers = 0;      // removed by the LOO residual test
  int used = 0;          // observations in the model
  double sigma = 0.0, lambda = 0.0;
  double cv_rms_px = 0.0;          // sqrt(trace C)
  std::vector<double> cv_errors;   // |e_i| of every used observation, px
  bool kept = false;
  std::string reason;              // why dropped
};

struct HeadingStats {
  int heading_id = 0;
  int images = 0;
  int bootstrap = -1;              // index into the training set
  int candidates_bootstrap = 0;    // prototypes available
  double candidates_per_image = 0.0;
  int prototypes = 0;              // tracked (the strongest max_prototypes candidates)
  int duplicates = 0;              // tracks merged as the same landmark
  int tracked = 0;                 // tracks with at least min_observations matches
  int kept = 0;
  double max_heading_deviation = 0.0;  // rad
  double seconds_attention = 0.0, seconds_tracking = 0.0, seconds_models = 0.0;
  std::vector<LandmarkDiagnostics> landmarks;  // one per non-duplicate track, id order
  std::vector<int> members;        // training-set indices of the group, in track image order
  std::vector<Track> tracks;       // ids = position in this vector; image = index into members
};

struct LearnResult {
  LandmarkMap map;
  std::vector<HeadingStats> stats;
};

// Progress: (stage, done, total); may be called from worker threads, never concurrently.
using LearnProgress = std::function<void(const std::string&, size_t, size_t)>;

// Learns every group (or only group `only_heading` when >= 0). `camera` must be valid when
// params.derotate is set. Throws std::invalid_argument on bad parameters or an unknown heading.
LearnResult learnMap(const TrainingSet& set, const std::vector<HeadingGroup>& groups,
                     const CameraInfo& camera, const LearnParams& params,
                     const LearnProgress& progress = {}, int only_heading = -1);

}  // namespace tether::landmarks
