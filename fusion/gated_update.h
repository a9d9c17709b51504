#pragma once
// One Kalman measurement update with a Mahalanobis (chi-square) gate, shared by the filters.

#include <Eigen/Core>
#include <cstdint>

namespace tether::fusion {

struct UpdateResult {
  enum class Status {
    kAccepted,        // applied
    kRejected,        // Mahalanobis distance beyond the gate: an outlier, not applied
    kTooOld,          // older than the odometry buffer reaches back: not applied
    kNotInitialized,  // the filter has no state yet
    kInvalid,         // degenerate (e.g. zero range, singular innovation covariance)
  };
  Status status = Status::kInvalid;
  double mahalanobis2 = 0.0;  // squared Mahalanobis distance of the innovation (if computed)
  int dof = 0;                // dimension of the observation
  bool accepted() const { return status == Status::kAccepted; }
};

struct GateCounts {
  int64_t accepted = 0;
  int64_t rejected = 0;  // by the gate
  int64_t too_old = 0;   // beyond the odometry buffer
  int64_t invalid = 0;
  int64_t total() const { return accepted + rejected + too_old + invalid; }
  void add(const UpdateResult& r);
  GateCounts& operator+=(const GateCounts& o);
};

// Gate thresholds for 1..6-dimensional observations at a given probability (e.g. 0.999: a
// correct observation is rejected with probability 0.001). probability <= 0 disables gating.
class Gate {
 public:
  explicit Gate(double probability = 0.999);
  double probability() const { return probability_; }
  bool enabled() const { return probability_ > 0.0; }
  double threshold(int dof) const;  // +inf when disabled

 private:
  double probability_;
  double thresholds_[7] = {};
};

// Extended Kalman update of (x, P) with innovation nu = z - h(x), Jacobian H and observation
// covariance R (everything else, e.g. the uncertainty of a known landmark, folded in already).
// Rejected (state untouched) when nu' S^-1 nu > gate.threshold(dim). Joseph form keeps P
// symmetric positive semi-definite. Angles in x are not wrapped here (the caller knows which).
UpdateResult gatedUpdate(Eigen::VectorXd& x, Eigen::MatrixXd& P, const Eigen::VectorXd& nu,
                         const Eigen::MatrixXd& H, const Eigen::MatrixXd& R, const Gate& gate);

}  // namespace tether::fusion
