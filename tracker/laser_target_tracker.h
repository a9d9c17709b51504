#pragma once
// The laser three-plane tracker (paper 1.4.3): finds the explorer's three-fin target in one
// planar scan and returns [ρ φ θ] with covariance.
//
// 1. Segment the scan (ScanSegmenter: range-jump clusters, split-and-merge, PCL RANSAC lines).
// 2. Hypotheses: pairs of fin-length segments whose lines cross at a point both segments start
//    from, at one of the target's three inter-fin angles (100°, 120°, 140°, all different, so
//    the pair tells which fins they are and hence the heading). A fin seen almost edge-on gives
//    no segment; then the other two fins (seen from outside, meeting behind it) still pair up.
// 3. Refine each hypothesis by fitting the rigid target (x, y, θ) to every beam it should
//    explain: Gauss-Newton on range residuals, each beam ray-cast against the three fins.
// 4. Verify strictly, and report nothing rather than something wrong: enough points on at
//    least two fins, residual RMS at the noise level, no beam measuring something in front of
//    the target (free space between the fins and the laser) nor passing through where a fin
//    should be, and no surface continuing past a fin tip (a fin ends; a wall does not).
//    Two accepted hypotheses at different places are ambiguous: no detection.
//
// With a prediction (the explorer's expected position in the sensor frame) only beams near it
// are examined, which is also much faster; without, the whole scan is searched.

#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

#include "common/angle.h"
#include "common/param_reader.h"
#include "common/pose2.h"
#include "common/target_geometry.h"
#include "tracker/laser_scan.h"
#include "tracker/scan_segmenter.h"
#include "tracker/three_plane_model.h"
#include "tracker/tracker_detection.h"

namespace tether::tracker {

struct LaserTrackerParams {
  common::ThreePlaneTarget target;
  SegmenterParams segmenter;
  // The scanner's range noise of one beam at range r and incidence a: sqrt(sigma² /
  // cos(a)^(2 incidence_exponent) + resolution² / 12 + (r tan(a) angular_jitter)²) (a weaker
  // echo at oblique incidence is noisier; output steps add their rounding; an error in a beam's
  // angle moves its hit along an oblique surface). Beams are weighted by it in the fit, and
  // residuals are judged against it.
  double sigma = 0.003;  // m, at normal incidence; floor of the fit's sigma
  double incidence_exponent = 0.0;
  double resolution = 0.0;           // m, the scanner's output step
  double angular_jitter = 0.0;       // rad, std of a beam's angle
  double min_segment_length = 0.05;  // m, shortest segment taken as (part of) a fin
  double length_tolerance = 0.04;    // m, a fin segment may exceed fin_length by this
  double centre_tolerance = 0.04;    // m, a segment may start this far before the centre
  double angle_tolerance = common::deg2rad(8.0);  // rad, pair angle vs. 100°/120°/140°
  double min_target_range = 0.35;                 // m, nearer target centres are not considered
  int min_points = 8;                             // supported beams in all
  int min_fin_points = 4;                         // supported beams on each of at least two fins
  double max_rms_sigma = 1.6;                     // accepted range-residual RMS, in units of sigma
  double support_sigma = 5.0;            // a beam supports the fit within this many sigma ...
  double support_min = 0.01;             // ... or this many metres, whichever is larger
  double max_violation_fraction = 0.10;  // beams contradicting the fit, of those it predicts
  double continuation_distance = 0.05;   // m, a point this near a fin just past the target's
                                         // angular extent means a surface continues: reject
  double foreground_gap = 0.5;           // m, beams stopped this far in front of a fin are
                                         // hidden by a foreground object, not contradictions
  double max_hidden_fraction = 0.2;      // of the predicted beams, at most this many hidden
  double ambiguity_distance = 0.10;      // m, accepted fits farther apart: ambiguous
  double ambiguity_cost = 100.0;         // accepted fits at one place but turned: the best one
                                         // stands only if its robust cost is lower by this
  // Without a prediction no gate keeps clutter out: a detection is taken only at this quality
  // (TrackerDetection::quality) or better. The highest value that loses none of the
  // simulator's whole-scan detections of tests/tracker's range and heading sweep; tracking
  // detections (gated) go lower but rarely (laser_tracker bench: quality_quantiles).
  double min_acquisition_quality = 0.65;
  int fit_iterations = 10;
  int max_hypotheses = 64;
  // s, one turn of the scanner's mirror: beam i is taken (angle_i - angle_0) / 2π of it after
  // beam 0, whose time the scan is stamped with; the detection's time_offset is its centre
  // beam's. 0: every beam at the stamp (a scan taken at one instant).
  double scan_period = 0.0;

  // Reads the keys of a YAML mapping (same names as the fields; target is not read: it is the
  // shared geometry). Unknown keys are errors (ParamReader::finish by the caller).
  void read(common::ParamReader& r);
  // The parameters for a scanner: "exact" (every beam at the scan's stamp, flat noise of
  // `sigma`: the simulator's ideal profile; the defaults above) or "accurange4000" (the paper's
  // scanner as the realistic profile simulates it: a 0.1 s turn, 1 cm output steps, noise
  // growing at oblique incidence, encoder jitter, and at least 8 points per fin on two fins at
  // its 12 m reach, as the paper saw). Throws std::invalid_argument naming an unknown one.
  static LaserTrackerParams forScanner(const std::string& name);
  // One beam's expected range noise (m) at that range and |cos| of incidence.
  double beamSigma(double range, double incidence_cos) const;
};

// Where the target is expected, in the sensor frame.
struct LaserPrediction {
  Eigen::Vector2d position = Eigen::Vector2d::Zero();  // m
  double gate_radius = 0.5;                            // m
};

// The outcome of fitting and checking one target pose against a scan.
struct LaserFitCheck {
  common::Pose2 pose;  // fitted, sensor frame
  Eigen::Matrix3d cov = Eigen::Matrix3d::Identity();
  int predicted = 0;           // beams the target should return (clear geometry)
  int support = 0;             // beams that fit
  int occluded = 0;            // measured just in front of the target (free space)
  int hidden = 0;              // stopped by something well in front (foreground_gap)
  int missing = 0;             // no return, or behind where a fin should be
  int continuation = 0;        // surfaces continuing past a fin tip
  bool at_scan_edge = false;   // the field of view ends just past the target
  int fins_seen = 0;           // fins with >= min_fin_points support
  int second_fin_support = 0;  // support of the second best-supported fin
  double rms = 0.0;            // m, range residuals of the supporting beams
  double rms_sigma = 0.0;      // the same in units of each beam's expected noise
  std::vector<int> support_beams;
  std::string reject;  // empty when accepted, else why
};

class LaserTargetTracker {
 public:
  explicit LaserTargetTracker(const LaserTrackerParams& p = {});
  const LaserTrackerParams& params() const { return p_; }

  // Reasons when there is no detection: "no_points" (no valid beam examined), "no_fin_pair"
  // (no two segments form a fin pair), "ambiguous", or the reject reason of the best
  // hypothesis: "too_few_points", "one_fin", "residual", "free_space", "missing_returns",
  // "continuation", "scan_edge", "hidden", "out_of_gate"; without a prediction also
  // "low_quality" (min_acquisition_quality).
  TrackerResult detect(const LaserScan& scan,
                       const std::optional<LaserPrediction>& prediction = std::nullopt) const;

  // Refines `initial` on the scan and checks the result (exposed for tests and tools).
  LaserFitCheck fitAndCheck(const LaserScan& scan, const common::Pose2& initial) const;
  // Hypotheses (target poses in the sensor frame) from fin-segment pairs.
  std::vector<common::Pose2> hypotheses(const std::vector<ScanSegment>& segments,
                                        const std::optional<LaserPrediction>& prediction) const;

 private:
  std::vector<int> windowBeams(const LaserScan& scan, double centre_angle, double half_width) const;
  LaserFitCheck check(const LaserScan& scan, const common::Pose2& pose) const;
  // Sum over the beams around window_pose of min(e², 25), e the range residual of `pose` in
  // sigmas; points among the fins that `pose` does not explain cost 25 too.
  double robustCost(const LaserScan& scan, const common::Pose2& pose,
                    const common::Pose2& window_pose) const;
  // The beams detect examines, in scan order: the prediction's window, else the whole scan
  // (a full circle from its largest gap, so that no cluster is cut at the seam).
  std::vector<int> beamOrder(const LaserScan& scan,
                             const std::optional<LaserPrediction>& prediction) const;
  // Every hypothesis and, where a fin is poorly seen, its relabellings fitted and checked; the
  // accepted fits (near-duplicates merged), best first. None: *reason says why.
  std::vector<LaserFitCheck> acceptedFits(const LaserScan& scan,
                                          const std::vector<common::Pose2>& hyps,
                                          const std::optional<LaserPrediction>& prediction,
                                          std::string* reason) const;
  // True when another accepted fit is far from the best, or turned and not clearly worse.
  bool ambiguous(const LaserScan& scan, const std::vector<LaserFitCheck>& accepted) const;
  TrackerDetection detectionFrom(const LaserFitCheck& best, const LaserScan& scan) const;

  LaserTrackerParams p_;
  ThreePlaneModel model_;
  ScanSegmenter segmenter_;
};

}  // namespace tether::tracker
