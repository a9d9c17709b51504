#pragma once
// The learning stage (paper §1.5, Fig. 1.4): per heading group, attention on every image, tracking
// of the candidates of a few bootstrap images over the pose space, an RBF model per tracked
// landmark with hyper-parameters chosen by leave-one-out error, and the selection of the useful
// landmarks by their LOO covariance C.
//
// Bootstrap images (the paper: landmarks are "initially selected from a subset of the training
// images"): the first is the image nearest the centroid of the poses; each next one is the image
// seen by the fewest tracked landmarks so far (ties: the farthest from the earlier bootstraps),
// until every image is seen by min_coverage landmarks or max_bootstraps were used. A feature of
// one image is visible only from part of a large pose space (near a wall the view narrows, far
// from it features shrink), so one bootstrap leaves the rest of the space without landmarks.
// Candidates of a bootstrap that an earlier track already follows there are not tracked again.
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
#include "landmarks/rbf_model.h"
#include "learning/landmark_tracker.h"
#include "learning/training_set.h"

namespace tether::learning {

struct LearnParams {
  // The attention operator with t = 0 (maxima above the mean): twice the prototypes of t = 1
  // per bootstrap image on lab views (an image with one high-contrast texture otherwise keeps
  // only a handful).
  landmarks::AttentionParams attention = [] {
    landmarks::AttentionParams a;
    a.threshold_sigmas = 0.0;
    return a;
  }();
  landmarks::TrackingParams tracking;
  landmarks::HyperSearchParams hyper;
  int min_observations = 15;  // drop landmarks matched in fewer images
  // The a-priori utility: landmarks are dropped when sqrt(trace C) exceeds max_cv_rms_px, or
  // their LOO errors in pose units (|e_i| over how fast the landmark moves in the image at that
  // pose, px per m) exceed max_cv_pose_m. A landmark on a near wall moves 100 px per 20 cm
  // step: its model errs by several px and still places the robot to a few cm.
  double max_cv_rms_px = 12.0;
  double max_cv_pose_m = 0.05;
  double outlier_sigmas = 4.0;      // LOO residuals beyond this many robust sigmas ...
  double outlier_min_px = 3.0;      // ... and beyond this many px are mismatches: removed, refit
  double duplicate_px = 2.0;        // two tracks this close in most shared images are one landmark
                                    // (the longer one stays) ...
  double duplicate_model_px = 3.0;  // ... and two kept landmarks this close: the smaller C stays
                                    // (one feature tracked from two bootstraps drifts 2-3 px)
  // Templates stored per landmark, spread over the pose space (farthest-point sampling): at
  // most max_templates, and with template_spacing > 0 added until every observation is within
  // that many median training spacings of one (the localizer matches the nearest one; a
  // template taken 1 m away from a wall 1 m ahead shows the feature at half the scale).
  int max_templates = 12;
  double template_spacing = 0.0;
  // A bootstrap candidate whose patch correlates above this anywhere else in its image (more
  // than a patch away) is a period of a repeated texture (feature_distinctiveness.h). 1: no
  // test. Dense templates and
  // scaled tracking templates halve the rejections at 40 cm spacing but admit aliased poses on
  // periodic textures; this test removes those and many good features with them.
  double max_self_similarity = 1.0;
  int max_bootstraps = 32;  // bootstrap images per heading group (see above) ...
  int min_coverage = 30;    // ... until every image is seen by this many tracked landmarks
  bool derotate = true;     // see above
  // Each training image's attitude (tilt, roll, heading error: image_attitude.h) estimated
  // from its landmarks' residuals and taken out before the models are fitted; the first fits
  // use an RBF width of attitude_sigma_spacings median spacings and ridge attitude_lambda, and
  // an image needs attitude_min_support residuals. Where the images' median tilt is under
  // attitude_min_median_px (a level camera) they are left as they are.
  bool level_images = true;
  double attitude_min_median_px = 1.0;
  double attitude_sigma_spacings = 3.0;
  double attitude_lambda = 1e-3;
  int attitude_min_support = 6;
  bool epipolar_search = true;   // underdetermined tracking steps search along the epipolar
                                 // segment (landmark_tracker.h; needs the intrinsics)
  bool scale_templates = false;  // tracking templates resampled by the depth ratio (ditto)
  uint64_t seed = 1;             // the hyper-parameter search's subsets derive from it

  void validate() const;
};

struct LandmarkDiagnostics {
  int id = -1;
  int track_length = 0;  // matches found by tracking
  int outliers = 0;      // removed by the LOO residual test
  int used = 0;          // observations in the model
  double sigma = 0.0, lambda = 0.0;
  double cv_rms_px = 0.0;         // sqrt(trace C)
  double cv_pose_rms_m = 0.0;     // the LOO errors in pose units (landmark_fitting.cpp)
  std::vector<double> cv_errors;  // |e_i| of every used observation, px
  bool kept = false;
  std::string reason;  // why dropped
};

struct HeadingStats {
  int heading_id = 0;
  int images = 0;
  int bootstrap = -1;              // the first bootstrap image, index into the training set
  std::vector<int> bootstraps;     // every bootstrap image, in order (training-set indices)
  int candidates_bootstrap = 0;    // candidates of the bootstrap images
  int min_coverage = 0;            // fewest tracked landmarks seeing one image, at the end
  int images_covered = 0;          // images seen by at least params' min_coverage of them
  std::vector<int> unseen_images;  // seen by none (e.g. a blank wall close ahead), set indices
  double candidates_per_image = 0.0;
  int prototypes = 0;                     // tracked (per bootstrap, its strongest max_prototypes
                                          // candidates not already followed by a track)
  int duplicates = 0;                     // tracks merged as the same landmark
  int repetitive = 0;                     // bootstrap candidates not tracked: not distinctive
  int tracked = 0;                        // tracks with at least min_observations matches
  int images_levelled = 0;                // images whose attitude was estimated (level_images)
  double median_attitude_shift_px = 0.0;  // their median common feature motion
  int kept = 0;
  double max_heading_deviation = 0.0;  // rad
  double seconds_attention = 0.0, seconds_tracking = 0.0, seconds_models = 0.0;
  std::vector<LandmarkDiagnostics> landmarks;  // one per non-duplicate track, id order
  std::vector<int> members;   // training-set indices of the group, in track image order
  std::vector<Track> tracks;  // ids = position in this vector; image = index into members
};

struct LearnResult {
  landmarks::LandmarkMap map;
  std::vector<HeadingStats> stats;
};

// Progress: (stage, done, total); may be called from worker threads, never concurrently.
using LearnProgress = std::function<void(const std::string&, size_t, size_t)>;

// Learns every group (or only group `only_heading` when >= 0). `camera` must be valid when
// params.derotate is set. Throws std::invalid_argument on bad parameters or an unknown heading.
LearnResult learnMap(const TrainingSet& set, const std::vector<HeadingGroup>& groups,
                     const landmarks::CameraInfo& camera, const LearnParams& params,
                     const LearnProgress& progress = {}, int only_heading = -1);

}  // namespace tether::learning
