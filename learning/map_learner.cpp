#include "learning/map_learner.h"

#include "learning/image_attitude.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <mutex>
#include <optional>
#include <stdexcept>

#include <Eigen/SVD>

#include "common/angle.h"
#include "learning/feature_distinctiveness.h"
#include "landmarks/heading_warp.h"
#include "landmarks/map_area.h"

namespace tether::landmarks {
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

double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
  return v[v.size() / 2];
}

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

struct ModelInput {
  Eigen::MatrixXd X, Z;     // poses and (derotated) image positions
  std::vector<int> obs;     // indices into the track's observations
};

// The track's observations as model input: derotated to the group's heading when `derotate`,
// and levelled by their image's attitude when `attitudes` is given (indexed by group image).
ModelInput modelInput(const Track& t, const std::vector<int>& members, const TrainingSet& set,
                      const CameraInfo& camera, double reference_theta, bool derotate,
                      const std::vector<ImageAttitude>* attitudes = nullptr) {
  const Eigen::Vector2d centre(camera.cx, camera.cy);
  ModelInput in;
  std::vector<Eigen::Vector2d> z;
  for (size_t k = 0; k < t.observations.size(); ++k) {
    const TrackObservation& o = t.observations[k];
    const common::Pose2& pose = set.images[members[o.image]].pose;
    Eigen::Vector2d uv = o.uv;
    if (derotate) {
      try {
        uv = warpPixelByTurn(uv, common::angleDiff(reference_theta, pose.theta), camera);
      } catch (const std::domain_error&) {
        continue;  // a heading far off the group's: the observation is not usable
      }
    }
    if (attitudes) uv = (*attitudes)[o.image].level(uv, centre);
    in.obs.push_back(static_cast<int>(k));
    z.push_back(uv);
  }
  const Eigen::Index n = static_cast<Eigen::Index>(in.obs.size());
  in.X.resize(n, 2);
  in.Z.resize(n, 2);
  for (Eigen::Index r = 0; r < n; ++r) {
    const common::Pose2& pose = set.images[members[t.observations[in.obs[r]].image]].pose;
    in.X.row(r) << pose.x, pose.y;
    in.Z.row(r) = z[r].transpose();
  }
  return in;
}

ModelInput subset(const ModelInput& in, const std::vector<char>& keep) {
  ModelInput out;
  for (size_t r = 0; r < in.obs.size(); ++r)
    if (keep[r]) out.obs.push_back(static_cast<int>(r));
  const Eigen::Index n = static_cast<Eigen::Index>(out.obs.size());
  out.X.resize(n, 2);
  out.Z.resize(n, 2);
  for (Eigen::Index r = 0; r < n; ++r) {
    out.X.row(r) = in.X.row(out.obs[r]);
    out.Z.row(r) = in.Z.row(out.obs[r]);
    out.obs[r] = in.obs[out.obs[r]];
  }
  return out;
}

// Fits one landmark; fills the diagnostics; returns false if the landmark is dropped.
bool buildModel(const Track& t, int id, const std::vector<int>& members, const TrainingSet& set,
                const CameraInfo& camera, const HeadingGroup& g, const LearnParams& p,
                const std::vector<ImageAttitude>& attitudes, double spacing, LandmarkModel* model,
                LandmarkDiagnostics* diag) {
  diag->id = id;
  diag->track_length = static_cast<int>(t.observations.size());
  ModelInput in = modelInput(t, members, set, camera, g.reference_theta, p.derotate,
                             attitudes.empty() ? nullptr : &attitudes);
  auto tooFew = [&](int n) {
    if (n >= std::max(p.min_observations, 4)) return false;
    diag->reason = "too few observations (" + std::to_string(n) + ")";
    return true;
  };
  if (tooFew(static_cast<int>(in.obs.size()))) return false;
  HyperSearchParams hp = p.hyper;
  hp.seed = p.seed ^ (0x9E3779B97F4A7C15ull * static_cast<uint64_t>(id + 1 + 1000 * g.heading_id));
  HyperSearchResult hr;
  Eigen::MatrixXd E;
  try {
    hr = selectHyperParameters(in.X, in.Z, hp);
    E = looResiduals(in.X, in.Z, hr.sigma, hr.lambda);
    if (p.outlier_sigmas > 0.0) {
      std::vector<double> norms(E.rows());
      for (Eigen::Index r = 0; r < E.rows(); ++r) norms[r] = E.row(r).norm();
      const double thr = std::max(p.outlier_sigmas * 1.4826 * median(norms), p.outlier_min_px);
      std::vector<char> keep(norms.size());
      int out = 0;
      for (size_t r = 0; r < norms.size(); ++r) {
        keep[r] = norms[r] <= thr;
        out += !keep[r];
      }
      if (out > 0) {
        diag->outliers = out;
        in = subset(in, keep);
        if (tooFew(static_cast<int>(in.obs.size()))) return false;
        hr = selectHyperParameters(in.X, in.Z, hp);
        E = looResiduals(in.X, in.Z, hr.sigma, hr.lambda);
      }
    }
  } catch (const std::exception& e) {
    diag->reason = std::string("model fit failed: ") + e.what();
    return false;
  }
  const Eigen::Index n = in.X.rows();
  diag->used = static_cast<int>(n);
  diag->sigma = hr.sigma;
  diag->lambda = hr.lambda;
  const Eigen::Matrix2d C = E.transpose() * E / static_cast<double>(n);
  diag->cv_rms_px = std::sqrt(C.trace());
  diag->cv_errors.resize(n);
  for (Eigen::Index r = 0; r < n; ++r) diag->cv_errors[r] = E.row(r).norm();
  try {
    model->rbf = RbfModel::fit(in.X, in.Z, hr.sigma, hr.lambda);
  } catch (const std::exception& e) {
    diag->reason = std::string("final fit failed: ") + e.what();
    return false;
  }
  // The LOO error in pose units: how far the pose must move, along the direction the landmark
  // moves fastest in the image, to explain it (|e_i| / largest singular value of df/dx).
  double pose2 = 0.0;
  for (Eigen::Index r = 0; r < n; ++r) {
    Eigen::MatrixXd J;
    model->rbf.predict(in.X.row(r).transpose(), &J);
    const double gain = Eigen::JacobiSVD<Eigen::MatrixXd>(J).singularValues()(0);  // px/m
    const double e = E.row(r).norm() / std::max(gain, 1e-6);
    pose2 += e * e;
  }
  diag->cv_pose_rms_m = std::sqrt(pose2 / static_cast<double>(n));
  if (!(diag->cv_rms_px <= p.max_cv_rms_px)) {
    diag->reason = "cross-validation error too large (" + std::to_string(diag->cv_rms_px) + " px)";
    return false;
  }
  if (!(diag->cv_pose_rms_m <= p.max_cv_pose_m)) {
    diag->reason = "cross-validation error too large in pose units (" +
                   std::to_string(diag->cv_pose_rms_m) + " m)";
    return false;
  }
  model->id = id;
  model->observation_count = static_cast<int>(n);
  model->prototype_uv = t.observations.front().uv;
  model->reference_theta = g.reference_theta;
  model->camera = camera;
  model->cv_covariance = C;
  // Templates spread over the pose space: farthest-point sampling from the first used match.
  std::vector<double> dist(n, std::numeric_limits<double>::infinity());
  int next = 0;
  for (int k = 0; k < std::min<int>(p.max_templates, static_cast<int>(n)); ++k) {
    if (k > 0 && !(dist[next] > p.template_spacing * spacing)) break;  // all covered
    const TrackObservation& o = t.observations[in.obs[next]];
    const TrainingImage& im = set.images[members[o.image]];
    LandmarkTemplate tp;
    tp.x = im.pose.x;
    tp.y = im.pose.y;
    tp.theta = im.pose.theta;
    tp.uv = o.uv;
    tp.patch = extractPatch(im.image, o.uv, p.tracking.patch_half);
    model->templates.push_back(std::move(tp));
    for (Eigen::Index r = 0; r < n; ++r)
      dist[r] = std::min(dist[r], (in.X.row(r) - in.X.row(next)).norm());
    next = static_cast<int>(std::max_element(dist.begin(), dist.end()) - dist.begin());
    if (!(dist[next] > 0.0)) break;
  }
  diag->kept = true;
  return true;
}

// Every image's attitude from the residuals of all its tracked landmarks against models fitted
// with fixed, smooth hyper-parameters (leave-one-out, so an image's own rocking does not enter
// its prediction); twice, the second round on levelled observations (image_attitude.h).
std::vector<ImageAttitude> estimateAttitudes(const std::vector<Track>& tracks,
                                             const std::vector<int>& members,
                                             const TrainingSet& set, const CameraInfo& camera,
                                             const HeadingGroup& g, const LearnParams& p,
                                             double spacing) {
  const int n = static_cast<int>(members.size());
  std::vector<ImageAttitude> att(n);
  const Eigen::Vector2d centre(camera.cx, camera.cy);
  for (int round = 0; round < 2; ++round) {
    std::vector<std::vector<Eigen::Vector2d>> uv(n), res(n);
    for (const Track& t : tracks) {
      if (static_cast<int>(t.observations.size()) < std::max(p.min_observations, 8)) continue;
      const ModelInput in =
          modelInput(t, members, set, camera, g.reference_theta, p.derotate, &att);
      Eigen::MatrixXd E;
      try {
        E = looResiduals(in.X, in.Z, p.attitude_sigma_spacings * spacing, p.attitude_lambda);
      } catch (const std::exception&) {
        continue;
      }
      for (Eigen::Index r = 0; r < E.rows(); ++r) {
        const int image = t.observations[in.obs[r]].image;
        uv[image].push_back(in.Z.row(r).transpose());
        res[image].push_back(E.row(r).transpose());
      }
    }
    for (int i = 0; i < n; ++i) {
      const ImageAttitude d = fitImageAttitude(uv[i], res[i], centre, p.attitude_min_support);
      att[i].shift_px += d.shift_px;
      att[i].roll_rad += d.roll_rad;
      att[i].support = d.support;
    }
  }
  return att;
}

// The attitudes to take out of the group's images (empty: a level camera, nothing to take
// out); the median shift and the images levelled go into the stats.
std::vector<ImageAttitude> levelling(const std::vector<Track>& tracks,
                                     const std::vector<int>& members, const TrainingSet& set,
                                     const CameraInfo& camera, const HeadingGroup& g,
                                     const LearnParams& p, double spacing, HeadingStats* st) {
  std::vector<ImageAttitude> attitudes =
      estimateAttitudes(tracks, members, set, camera, g, p, spacing);
  std::vector<double> shift;
  for (const auto& a : attitudes) {
    if (a.support > 0) shift.push_back(a.shift_px.norm());
  }
  st->median_attitude_shift_px = median(shift);
  // Images that do not rock beyond the models' noise are left as they are.
  if (st->median_attitude_shift_px < p.attitude_min_median_px) return {};
  st->images_levelled = static_cast<int>(shift.size());
  return attitudes;
}

void learnGroup(const TrainingSet& set, const HeadingGroup& g, const CameraInfo& camera,
                const LearnParams& p, const LearnProgress& progress, HeadingMap* hm,
                HeadingStats* st) {
  const int n = static_cast<int>(g.members.size());
  st->heading_id = g.heading_id;
  st->images = n;
  st->members = g.members;
  st->max_heading_deviation = g.max_deviation;
  hm->heading_id = g.heading_id;
  hm->reference_theta = g.reference_theta;
  hm->training_images = n;
  std::vector<cv::Mat> images(n);
  std::vector<Eigen::Vector2d> poses(n);
  hm->bounds = {std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity(),
                std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity()};
  for (int i = 0; i < n; ++i) {
    const TrainingImage& im = set.images[g.members[i]];
    images[i] = im.image;
    poses[i] = im.pose.translation();
    hm->bounds.x_min = std::min(hm->bounds.x_min, im.pose.x);
    hm->bounds.x_max = std::max(hm->bounds.x_max, im.pose.x);
    hm->bounds.y_min = std::min(hm->bounds.y_min, im.pose.y);
    hm->bounds.y_max = std::max(hm->bounds.y_max, im.pose.y);
  }
  const std::string tag = "heading " + std::to_string(g.heading_id) + ": ";

  // 1. Attention on every image (the bootstrap images' candidates become the prototypes).
  auto t0 = std::chrono::steady_clock::now();
  std::vector<std::vector<Candidate>> candidates(n);
  long long total_candidates = 0;
  {
    ProgressSink sink(progress, tag + "attention", n);
#pragma omp parallel for schedule(dynamic, 4) reduction(+ : total_candidates)
    for (int i = 0; i < n; ++i) {
      candidates[i] = detectCandidates(images[i], p.attention);
      total_candidates += static_cast<long long>(candidates[i].size());
      sink.tick();
    }
  }
  st->candidates_per_image = n > 0 ? static_cast<double>(total_candidates) / n : 0.0;
  st->seconds_attention = secondsSince(t0);

  // 2. Tracking over the pose space, from bootstrap images chosen where landmarks are missing.
  t0 = std::chrono::steady_clock::now();
  const auto neighbours = poseNeighbours(poses, p.tracking);
  std::optional<TrackingGeometry> geometry;
  if (camera.valid() && p.epipolar_search) {
    geometry.emplace();
    geometry->camera = camera;
    geometry->scale_templates = p.scale_templates;
    for (int i = 0; i < n; ++i) geometry->headings.push_back(set.images[g.members[i]].pose.theta);
  }
  std::vector<Track> tracks;
  std::vector<int> coverage(n, 0);  // tracks of min_observations or more that see each image
  std::vector<char> used(n, 0);
  int boot = bootstrapIndex(poses);
  st->bootstrap = g.members[boot];
  {
    ProgressSink sink(progress, tag + "tracking", static_cast<size_t>(p.max_bootstraps));
    for (int round = 0; round < p.max_bootstraps && boot >= 0; ++round) {
      used[boot] = 1;
      st->bootstraps.push_back(g.members[boot]);
      st->candidates_bootstrap += static_cast<int>(candidates[boot].size());
      // Where earlier tracks already follow a feature in this image.
      std::vector<Eigen::Vector2d> followed;
      for (const Track& t : tracks)
        for (const TrackObservation& o : t.observations)
          if (o.image == boot) followed.push_back(o.uv);
      // Not followed yet, and distinctive in the image (not a period of a repeated texture).
      const std::vector<Candidate>& cands = candidates[boot];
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
            similarity[k] = selfSimilarity(images[boot], cands[k].uv, p.tracking.patch_half,
                                           2 * p.tracking.patch_half);
        }
      }
      std::vector<Candidate> protos;
      for (size_t k = 0; k < cands.size(); ++k) {
        if (static_cast<int>(protos.size()) >= p.tracking.max_prototypes) break;
        if (!fresh_cand[k]) continue;
        if (similarity[k] > p.max_self_similarity) {
          ++st->repetitive;
          continue;
        }
        protos.push_back(cands[k]);
      }
      std::vector<Track> fresh(protos.size());
#pragma omp parallel for schedule(dynamic, 1)
      for (int k = 0; k < static_cast<int>(protos.size()); ++k) {
        fresh[k] = trackFeature(images, poses, neighbours, boot, protos[k].uv, p.tracking,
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
      // The next bootstrap: of the images seen by fewer than min_coverage landmarks, the one
      // farthest from the earlier bootstraps (so that a place where nothing can be tracked,
      // e.g. right in front of a wall, does not draw every later bootstrap to it).
      boot = -1;
      double best_far = -1.0;
      for (int i = 0; i < n; ++i) {
        if (used[i] || coverage[i] >= p.min_coverage) continue;
        double far = std::numeric_limits<double>::infinity();
        for (int b = 0; b < n; ++b)
          if (used[b]) far = std::min(far, (poses[i] - poses[b]).norm());
        if (far > best_far) {
          boot = i;
          best_far = far;
        }
      }
    }
    sink.finish();
  }
  st->min_coverage = n > 0 ? *std::min_element(coverage.begin(), coverage.end()) : 0;
  st->images_covered = static_cast<int>(
      std::count_if(coverage.begin(), coverage.end(), [&](int c) { return c >= p.min_coverage; }));
  for (int i = 0; i < n; ++i)
    if (coverage[i] == 0) st->unseen_images.push_back(g.members[i]);
  // Two prototypes can lock onto one feature: keep the longer track.
  std::vector<int> order(tracks.size());
  for (size_t k = 0; k < order.size(); ++k) order[k] = static_cast<int>(k);
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) {
    return tracks[a].observations.size() > tracks[b].observations.size();
  });
  for (int k : order) {
    bool dup = false;
    for (const Track& t : st->tracks) {
      if (sameLandmark(t, tracks[k], n, p.duplicate_px)) {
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
  st->seconds_tracking = secondsSince(t0);

  // 3. Models and selection.
  t0 = std::chrono::steady_clock::now();
  const double spacing = medianSpacing(poses);
  const int nt = static_cast<int>(st->tracks.size());
  const std::vector<ImageAttitude> attitudes =
      p.level_images ? levelling(st->tracks, g.members, set, camera, g, p, spacing, st)
                     : std::vector<ImageAttitude>();
  std::vector<LandmarkModel> models(nt);
  std::vector<char> ok(nt, 0);
  st->landmarks.assign(nt, {});
  {
    ProgressSink sink(progress, tag + "models", nt);
#pragma omp parallel for schedule(dynamic, 1)
    for (int k = 0; k < nt; ++k) {
      ok[k] = buildModel(st->tracks[k], k, g.members, set, camera, g, p, attitudes, spacing,
                         &models[k], &st->landmarks[k]);
      sink.tick();
    }
  }
  // One feature tracked from two bootstrap images can drift apart by more than duplicate_px
  // (template chaining); as two landmarks it would count twice: the better model stays.
  std::vector<int> by_cv;
  for (int k = 0; k < nt; ++k)
    if (ok[k]) by_cv.push_back(k);
  std::stable_sort(by_cv.begin(), by_cv.end(), [&](int a, int b) {
    return st->landmarks[a].cv_rms_px < st->landmarks[b].cv_rms_px;
  });
  std::vector<int> unique;
  for (int k : by_cv) {
    int same = -1;
    for (int u : unique) {
      if (sameLandmark(st->tracks[u], st->tracks[k], n, p.duplicate_model_px)) {
        same = u;
        break;
      }
    }
    if (same < 0) {
      unique.push_back(k);
      continue;
    }
    ok[k] = 0;
    st->landmarks[k].kept = false;
    st->landmarks[k].reason = "duplicate of landmark " + std::to_string(same);
    ++st->duplicates;
  }
  for (int k = 0; k < nt; ++k) {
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
                     const CameraInfo& camera, const LearnParams& params,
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
    HeadingMap hm;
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

}  // namespace tether::landmarks
