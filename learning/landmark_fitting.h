#pragma once
// From a tracked landmark to its model (paper §1.5): the observations derotated to the group's
// heading and levelled, an RBF model with hyper-parameters chosen by leave-one-out error,
// outliers by LOO residual removed and the model refitted, the acceptance tests on the LOO
// error, and templates spread over the pose space. Levelling estimates each image's attitude
// (image_attitude.h) from all the group's tracks before the models are fitted.

#include <vector>

#include "landmarks/landmark_map.h"
#include "learning/image_attitude.h"
#include "learning/landmark_tracker.h"
#include "learning/map_learner.h"
#include "learning/training_set.h"

namespace tether::learning {

// The attitudes to take out of the group's images (empty: a level camera, nothing to take
// out); the median shift and the images levelled go into `st`. `members` are the group's
// training-set indices (the tracks' image indices point into them); `spacing` is the median
// spacing of the group's poses (m).
std::vector<ImageAttitude> levelGroupImages(const std::vector<Track>& tracks,
                                            const std::vector<int>& members, const TrainingSet& set,
                                            const landmarks::CameraInfo& camera,
                                            const HeadingGroup& g, const LearnParams& p,
                                            double spacing, HeadingStats* st);

// Fits landmark `id` of group `g` from its track `t` into `model`; fills `diag` (with the
// reason when dropped); returns false if the landmark is dropped. `attitudes` as from
// levelGroupImages (empty: none taken out).
bool fitLandmarkModel(const Track& t, int id, const std::vector<int>& members,
                      const TrainingSet& set, const landmarks::CameraInfo& camera,
                      const HeadingGroup& g, const LearnParams& p,
                      const std::vector<ImageAttitude>& attitudes, double spacing,
                      landmarks::LandmarkModel* model, LandmarkDiagnostics* diag);

}  // namespace tether::learning
