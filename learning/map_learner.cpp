#include "learning/map_learner.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <mutex>
#include <optional>
#include <stdexcept>

#include "landmarks/map_area.h"
#include "learning/feature_distinctiveness.h"
#include "learning/landmark_fitting.h"

namespace tether::learning {
namespace {

double secondsSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// Serializes progress reports from the worker threads.
class ProgressSink {
 public:
  ProgressSink(const LearnProgress& fn, std::string stage, size_t total)
      : fn_(fn), stage_(std::move(stage)), total_(total) {
    if (fn_) fn_(stage_, 0, total_);
  }
  void tick() {
    if (!fn_) {
      ++done_;
      return;
    }
    std::lock_guard<std::mutex> lock(mu_);  // in order: counted and reported under one lock
    fn_(stage_, ++done_, total_);
  }
  // A stage that ends before `total` (e.g. fewer bootstrap images were needed).
  void finish() {
    if (fn_ && done_ < total_) fn_(stage_, total_, total_);
  }

 private:
  const LearnProgress& fn_;
  std::string stage_;
  size_t total_;
  size_t done_ = 0;
  std::mutex mu_;
};

// True if b repeats a: within duplicate_px in most of the images both matched.
bool sameLandmark(const Track& a, const Track& b, int n_images, double px) {
  std::vector<const TrackObservation*> at(n_images, nullptr);
  for (const auto& o : a.observations) at[o.image] = &o;
  int common = 0, close = 0;
  for (const auto& o : b.observations) {
    if (!at[o.image]) continue;
    ++common;
    if ((at[o.image]->uv - o.uv).norm() <= px) ++close;
  }
  return common > 0 && close * 2 > common;
}

// The group's images and the (x, y) they were taken at, in member order.
struct GroupImages {
  std::vector<cv::Mat> images;
  std::vector<Eigen::Vector2d> poses;
};

// The group's images; fills what the map and the stats say of the group itself (its heading,
// its images and the bounds of their poses).
GroupImages describeGroup(const TrainingSet& set, const HeadingGroup& g, landmarks::HeadingMap* hm,
                          HeadingStats* st) {
  const int n = static_cast<int>(g.members.size());
  st->heading_id = g.heading_id;
  st->images = n;
  st->members = g.members;
  st->max_heading_deviation = g.max_deviation;
  hm->heading_id = g.heading_id;
  hm->reference_theta = g.reference_theta;
  hm->training_images = n;
  GroupImages gi;
  gi.images.resize(n);
  gi.poses.resize(n);
  hm->bounds = {std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity(),
                std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity()};
  for (int i = 0; i < n; ++i) {
    const TrainingImage& im = set.images[g.members[i]];
    gi.images[i] = im.image;
    gi.poses[i] = im.pose.translation();
    hm->bounds.x_min = std::min(hm->bounds.x_min, im.pose.x);
    hm->bounds.x_max = std::max(hm->bounds.x_max, im.pose.x);
    hm->bounds.y_min = std::min(hm->bounds.y_min, im.pose.y);
    hm->bounds.y_max = std::max(hm->bounds.y_max, im.pose.y);
  }
  return gi;
}

// Attention on every image (the bootstrap images' candidates become the prototypes).
std::vector<std::vector<landmarks::Candidate>> detectAllCandidates(
    const std::vector<cv::Mat>& images, const LearnParams& p, const LearnProgress& progress,
    const std::string& stage, HeadingStats* st) {
  const int n = static_cast<int>(images.size());
  std::vector<std::vector<landmarks::Candidate>> candidates(n);
  long long total_candidates = 0;
  ProgressSink sink(progress, stage, n);
#pragma omp parallel for schedule(dynamic, 4) reduction(+ : total_candidates)
  for (int i = 0; i < n; ++i) {
    candidates[i] = landmarks::detectCandidates(images[i], p.attention);
    total_candidates += static_cast<long long>(candidates[i].size());
    sink.tick();
  }
  st->candidates_per_image = n > 0 ? static_cast<double>(total_candidates) / n : 0.0;
  return candidates;
}

// The camera geometry for epipolar search and template scaling (none without intrinsics or
// when epipolar search is off).
std::optional<TrackingGeometry> trackingGeometry(const TrainingSet& set, const HeadingGroup& g,
                                                 const landmarks::CameraInfo& camera,
                                                 const LearnParams& p) {
  std::optional<TrackingGeometry> geometry;
  if (camera.valid() && p.epipolar_search) {
    geometry.emplace();
    geometry->camera = camera;
    geometry->scale_templates = p.scale_templates;
    for (int member : g.members) geometry->headings.push_back(set.images[member].pose.theta);
  }
  return geometry;
}

// The candidates of bootstrap image `boot` worth tracking: not followed by an earlier track
// yet, and distinctive in the image (not a period of a repeated texture), strongest first.
std::vector<landmarks::Candidate> bootstrapPrototypes(
    const std::vector<landmarks::Candidate>& cands, const cv::Mat& image, int boot,
    const std::vector<Track>& tracks, const LearnParams& p, HeadingStats* st) {
  // Where earlier tracks already follow a feature in this image.
  std::vector<Eigen::Vector2d> followed;
  for (const Track& t : tracks)
    for (const TrackObservation& o : t.observations)
      if (o.image == boot) followed.push_back(o.uv);
  std::vector<char> fresh_cand(cands.size(), 0);
  for (size_t k = 0; k < cands.size(); ++k) {
    bool taken = false;
    for (const auto& f : followed)
      taken = taken || (f - cands[k].uv).norm() < p.attention.min_separation_px;
    fresh_cand[k] = !taken;
  }
  std::vector<double> similarity(cands.size(), -1.0);
  if (p.max_self_similarity < 1.0) {
#pragma omp parallel for schedule(dynamic, 4)
    for (int k = 0; k < static_cast<int>(cands.size()); ++k) {
      if (fresh_cand[k])
        similarity[k] =
            selfSimilarity(image, cands[k].uv, p.tracking.patch_half, 2 * p.tracking.patch_half);
    }
  }
  std::vector<landmarks::Candidate> protos;
  for (size_t k = 0; k < cands.size(); ++k) {
    if (static_cast<int>(protos.size()) >= p.tracking.max_prototypes) break;
    if (!fresh_cand[k]) continue;
    if (similarity[k] > p.max_self_similarity) {
      ++st->repetitive;
      continue;
    }
    protos.push_back(cands[k]);
  }
  return protos;
}

// The next bootstrap: of the images seen by fewer than min_coverage landmarks, the one farthest
// from the earlier bootstraps (so that a place where nothing can be tracked, e.g. right in
// front of a wall, does not draw every later bootstrap to it); -1 when every image is covered.
int nextBootstrap(const std::vector<Eigen::Vector2d>& poses, const std::vector<char>& used,
                  const std::vector<int>& coverage, int min_coverage) {
  const int n = static_cast<int>(poses.size());
  int boot = -1;
  double best_far = -1.0;
  for (int i = 0; i < n; ++i) {
    if (used[i] || coverage[i] >= min_coverage) continue;
    double far = std::numeric_limits<double>::infinity();
    for (int b = 0; b < n; ++b)
      if (used[b]) far = std::min(far, (poses[i] - poses[b]).norm());
    if (far > best_far) {
      boot = i;
      best_far = far;
    }
  }
  return boot;
}

// How well the tracks cover the group's images, into the stats.
void recordCoverage(const std::vector<int>& coverage, const std::vector<int>& members,
                    int min_coverage, HeadingStats* st) {
  const int n = static_cast<int>(coverage.size());
  st->min_coverage = n > 0 ? *std::min_element(coverage.begin(), coverage.end()) : 0;
  st->images_covered = static_cast<int>(
      std::count_if(coverage.begin(), coverage.end(), [&](int c) { return c >= min_coverage; }));
  for (int i = 0; i < n; ++i)
    if (coverage[i] == 0) st->unseen_images.push_back(members[i]);
}

// Tracking over the pose space, from bootstrap images chosen where landmarks are missing.
std::vector<Track> trackFromBootstraps(
    const GroupImages& gi, const std::vector<std::vector<landmarks::Candidate>>& candidates,
    const std::optional<TrackingGeometry>& geometry, const HeadingGroup& g, const LearnParams& p,
    const LearnProgress& progress, const std::string& stage, HeadingStats* st) {
  const int n = static_cast<int>(gi.images.size());
  const auto neighbours = poseNeighbours(gi.poses, p.tracking);
  std::vector<Track> tracks;
  std::vector<int> coverage(n, 0);  // tracks of min_observations or more that see each image
  std::vector<char> used(n, 0);
  int boot = bootstrapIndex(gi.poses);
  st->bootstrap = g.members[boot];
  ProgressSink sink(progress, stage, static_cast<size_t>(p.max_bootstraps));
  for (int round = 0; round < p.max_bootstraps && boot >= 0; ++round) {
    used[boot] = 1;
    st->bootstraps.push_back(g.members[boot]);
    st->candidates_bootstrap += static_cast<int>(candidates[boot].size());
    const std::vector<landmarks::Candidate> protos =
        bootstrapPrototypes(candidates[boot], gi.images[boot], boot, tracks, p, st);
    std::vector<Track> fresh(protos.size());
#pragma omp parallel for schedule(dynamic, 1)
    for (int k = 0; k < static_cast<int>(protos.size()); ++k) {
      fresh[k] = trackFeature(gi.images, gi.poses, neighbours, boot, protos[k].uv, p.tracking,
                              geometry ? &*geometry : nullptr);
      fresh[k].prototype = k;
    }
    st->prototypes += static_cast<int>(protos.size());
    for (Track& t : fresh) {
      if (static_cast<int>(t.observations.size()) >= p.min_observations)
        for (const TrackObservation& o : t.observations) ++coverage[o.image];
      tracks.push_back(std::move(t));
    }
    sink.tick();
    boot = nextBootstrap(gi.poses, used, coverage, p.min_coverage);
  }
  sink.finish();
  recordCoverage(coverage, g.members, p.min_coverage, st);
  return tracks;
}

// Two prototypes can lock onto one feature: of tracks that repeat each other the longer one
// goes into st->tracks.
void keepDistinctTracks(std::vector<Track> tracks, int n_images, const LearnParams& p,
                        HeadingStats* st) {
  std::vector<int> order(tracks.size());
  for (size_t k = 0; k < order.size(); ++k) order[k] = static_cast<int>(k);
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) {
    return tracks[a].observations.size() > tracks[b].observations.size();
  });
  for (int k : order) {
    bool dup = false;
    for (const Track& t : st->tracks) {
      if (sameLandmark(t, tracks[k], n_images, p.duplicate_px)) {
        dup = true;
        break;
      }
    }
    if (dup) {
      ++st->duplicates;
    } else {
      st->tracks.push_back(std::move(tracks[k]));
    }
  }
  for (const Track& t : st->tracks)
    st->tracked += static_cast<int>(t.observations.size()) >= p.min_observations;
}

// One model per track of st->tracks (in parallel) into `models`; ok[k] says whether model k
// passed, st->landmarks[k] why not.
std::vector<char> fitModels(const TrainingSet& set, const HeadingGroup& g,
                            const landmarks::CameraInfo& camera, const LearnParams& p,
                            const std::vector<ImageAttitude>& attitudes, double spacing,
                            const LearnProgress& progress, const std::string& stage,
                            std::vector<landmarks::LandmarkModel>* models, HeadingStats* st) {
  const int nt = static_cast<int>(st->tracks.size());
  models->assign(nt, {});
  std::vector<char> ok(nt, 0);
  st->landmarks.assign(nt, {});
  ProgressSink sink(progress, stage, nt);
#pragma omp parallel for schedule(dynamic, 1)
  for (int k = 0; k < nt; ++k) {
    ok[k] = fitLandmarkModel(st->tracks[k], k, g.members, set, camera, g, p, attitudes, spacing,
                             &(*models)[k], &st->landmarks[k]);
    sink.tick();
  }
  return ok;
}

// One feature tracked from two bootstrap images can drift apart by more than duplicate_px
// (template chaining); as two landmarks it would count twice: the better model stays, the
// other is marked in ok and st->landmarks.
void dropDuplicateModels(int n_images, const LearnParams& p, std::vector<char>* ok,
                         HeadingStats* st) {
  const int nt = static_cast<int>(ok->size());
  std::vector<int> by_cv;
  for (int k = 0; k < nt; ++k)
    if ((*ok)[k]) by_cv.push_back(k);
  std::stable_sort(by_cv.begin(), by_cv.end(), [&](int a, int b) {
    return st->landmarks[a].cv_rms_px < st->landmarks[b].cv_rms_px;
  });
  std::vector<int> unique;
  for (int k : by_cv) {
    int same = -1;
    for (int u : unique) {
      if (sameLandmark(st->tracks[u], st->tracks[k], n_images, p.duplicate_model_px)) {
        same = u;
        break;
      }
    }
    if (same < 0) {
      unique.push_back(k);
      continue;
    }
    (*ok)[k] = 0;
    st->landmarks[k].kept = false;
    st->landmarks[k].reason = "duplicate of landmark " + std::to_string(same);
    ++st->duplicates;
  }
}

void learnGroup(const TrainingSet& set, const HeadingGroup& g, const landmarks::CameraInfo& camera,
                const LearnParams& p, const LearnProgress& progress, landmarks::HeadingMap* hm,
                HeadingStats* st) {
  const GroupImages gi = describeGroup(set, g, hm, st);
  const int n = static_cast<int>(gi.images.size());
  const std::string tag = "heading " + std::to_string(g.heading_id) + ": ";

  auto t0 = std::chrono::steady_clock::now();
  const auto candidates = detectAllCandidates(gi.images, p, progress, tag + "attention", st);
  st->seconds_attention = secondsSince(t0);

  t0 = std::chrono::steady_clock::now();
  std::vector<Track> tracks = trackFromBootstraps(
      gi, candidates, trackingGeometry(set, g, camera, p), g, p, progress, tag + "tracking", st);
  keepDistinctTracks(std::move(tracks), n, p, st);
  st->seconds_tracking = secondsSince(t0);

  t0 = std::chrono::steady_clock::now();
  const double spacing = landmarks::medianSpacing(gi.poses);
  const std::vector<ImageAttitude> attitudes =
      p.level_images ? levelGroupImages(st->tracks, g.members, set, camera, g, p, spacing, st)
                     : std::vector<ImageAttitude>();
  std::vector<landmarks::LandmarkModel> models;
  std::vector<char> ok =
      fitModels(set, g, camera, p, attitudes, spacing, progress, tag + "models", &models, st);
  dropDuplicateModels(n, p, &ok, st);
  for (size_t k = 0; k < ok.size(); ++k) {
    if (ok[k]) hm->landmarks.push_back(std::move(models[k]));
  }
  st->kept = static_cast<int>(hm->landmarks.size());
  st->seconds_models = secondsSince(t0);
}

}  // namespace

void LearnParams::validate() const {
  attention.validate();
  tracking.validate();
  auto bad = [](const char* field, double v, const char* want) {
    throw std::invalid_argument(std::string("learning parameter ") + field + " = " +
                                std::to_string(v) + ": expected " + want);
  };
  if (min_observations < 4) bad("min_observations", min_observations, ">= 4");
  if (!(max_cv_rms_px > 0.0)) bad("max_cv_rms_px", max_cv_rms_px, "> 0");
  if (!(max_cv_pose_m > 0.0)) bad("max_cv_pose_m", max_cv_pose_m, "> 0");
  if (!(outlier_sigmas >= 0.0)) bad("outlier_sigmas", outlier_sigmas, ">= 0 (0 disables)");
  if (!(outlier_min_px >= 0.0)) bad("outlier_min_px", outlier_min_px, ">= 0");
  if (!(duplicate_px >= 0.0)) bad("duplicate_px", duplicate_px, ">= 0");
  if (!(duplicate_model_px >= 0.0)) bad("duplicate_model_px", duplicate_model_px, ">= 0");
  if (max_templates < 1) bad("max_templates", max_templates, ">= 1");
  if (!(template_spacing >= 0.0)) bad("template_spacing", template_spacing, ">= 0");
  if (max_bootstraps < 1) bad("max_bootstraps", max_bootstraps, ">= 1");
  if (min_coverage < 0) bad("min_coverage", min_coverage, ">= 0");
  if (!(hyper.lambda_min > 0.0 && hyper.lambda_max > hyper.lambda_min))
    bad("hyper.lambda_min/max", hyper.lambda_min, "0 < lambda_min < lambda_max");
  if (!(hyper.sigma_min_nn > 0.0 && hyper.sigma_max_extent > 0.0))
    bad("hyper.sigma_min_nn/sigma_max_extent", hyper.sigma_min_nn, "> 0");
  if (hyper.grid_sigma < 1 || hyper.grid_lambda < 1) bad("hyper.grid_*", hyper.grid_sigma, ">= 1");
}

LearnResult learnMap(const TrainingSet& set, const std::vector<HeadingGroup>& groups,
                     const landmarks::CameraInfo& camera, const LearnParams& params,
                     const LearnProgress& progress, int only_heading) {
  params.validate();
  if (set.images.empty()) throw std::invalid_argument("learnMap: no training images");
  const cv::Size size = set.images.front().image.size();
  if (camera.width != size.width || camera.height != size.height) {
    throw std::invalid_argument("learnMap: camera is " + std::to_string(camera.width) + "x" +
                                std::to_string(camera.height) + " but the images are " +
                                std::to_string(size.width) + "x" + std::to_string(size.height));
  }
  if (params.derotate && !camera.valid()) {
    throw std::invalid_argument("learnMap: derotation needs the camera intrinsics (fx, fy)");
  }
  LearnResult res;
  res.map.camera = camera;
  res.map.calibration = set.calibration;
  res.map.attention = params.attention;
  res.map.tracking = params.tracking;
  bool found = only_heading < 0;
  for (const HeadingGroup& g : groups) {
    if (only_heading >= 0 && g.heading_id != only_heading) continue;
    found = true;
    landmarks::HeadingMap hm;
    HeadingStats st;
    learnGroup(set, g, camera, params, progress, &hm, &st);
    res.map.headings.push_back(std::move(hm));
    res.stats.push_back(std::move(st));
  }
  if (!found) {
    std::string ids;
    for (const auto& g : groups) ids += (ids.empty() ? "" : ", ") + std::to_string(g.heading_id);
    throw std::invalid_argument("learnMap: no heading group " + std::to_string(only_heading) +
                                " (the data has: " + ids + ")");
  }
  return res;
}

}  // namespace tether::learning
