#include "learning/landmark_fitting.h"

#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "common/angle.h"
#include "landmarks/heading_warp.h"

namespace tether::learning {
namespace {

double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
  return v[v.size() / 2];
}

struct ModelInput {
  Eigen::MatrixXd X, Z;  // poses and (derotated) image positions
  std::vector<int> obs;  // indices into the track's observations
};

// The track's observations as model input: derotated to the group's heading when `derotate`,
// and levelled by their image's attitude when `attitudes` is given (indexed by group image).
ModelInput modelInput(const Track& t, const std::vector<int>& members, const TrainingSet& set,
                      const landmarks::CameraInfo& camera, double reference_theta, bool derotate,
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
        uv = landmarks::warpPixelByTurn(uv, common::angleDiff(reference_theta, pose.theta), camera);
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

// Every image's attitude from the residuals of all its tracked landmarks against models fitted
// with fixed, smooth hyper-parameters (leave-one-out, so an image's own rocking does not enter
// its prediction); twice, the second round on levelled observations (image_attitude.h).
std::vector<ImageAttitude> estimateAttitudes(const std::vector<Track>& tracks,
                                             const std::vector<int>& members,
                                             const TrainingSet& set,
                                             const landmarks::CameraInfo& camera,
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
        E = landmarks::looResiduals(in.X, in.Z, p.attitude_sigma_spacings * spacing,
                                    p.attitude_lambda);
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

}  // namespace

bool fitLandmarkModel(const Track& t, int id, const std::vector<int>& members,
                      const TrainingSet& set, const landmarks::CameraInfo& camera,
                      const HeadingGroup& g, const LearnParams& p,
                      const std::vector<ImageAttitude>& attitudes, double spacing,
                      landmarks::LandmarkModel* model, LandmarkDiagnostics* diag) {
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
  landmarks::HyperSearchParams hp = p.hyper;
  hp.seed = p.seed ^ (0x9E3779B97F4A7C15ull * static_cast<uint64_t>(id + 1 + 1000 * g.heading_id));
  landmarks::HyperSearchResult hr;
  Eigen::MatrixXd E;
  try {
    hr = landmarks::selectHyperParameters(in.X, in.Z, hp);
    E = landmarks::looResiduals(in.X, in.Z, hr.sigma, hr.lambda);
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
        hr = landmarks::selectHyperParameters(in.X, in.Z, hp);
        E = landmarks::looResiduals(in.X, in.Z, hr.sigma, hr.lambda);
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
    model->rbf = landmarks::RbfModel::fit(in.X, in.Z, hr.sigma, hr.lambda);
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
    landmarks::LandmarkTemplate tp;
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

std::vector<ImageAttitude> levelGroupImages(const std::vector<Track>& tracks,
                                            const std::vector<int>& members, const TrainingSet& set,
                                            const landmarks::CameraInfo& camera,
                                            const HeadingGroup& g, const LearnParams& p,
                                            double spacing, HeadingStats* st) {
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

}  // namespace tether::learning
