#pragma once
// The camera's attitude in one image, as the landmarks see it. On a real floor the robot rocks
// (tilt and roll of about a degree from image to image), which moves every feature of the image
// alike: tilt up or down, roll about the image centre. Against a landmark model that is smooth
// over the pose these common motions stand out in an image's residuals, so they are estimated
// there and taken out of the observations before the models are fitted (the map then describes
// a level camera). A common sideways motion is not estimated: a heading error or a sideways
// step in front of a wall gives it too, and the models must keep the latter.

#include <Eigen/Core>
#include <vector>

namespace tether::learning {

struct ImageAttitude {
  Eigen::Vector2d shift_px = Eigen::Vector2d::Zero();  // common motion (tilt: v only)
  double roll_rad = 0.0;                               // rotation about the image centre
  int support = 0;                                     // residuals the fit rests on (0: none)

  // Where the feature at `uv` would be with the attitude taken out.
  Eigen::Vector2d level(const Eigen::Vector2d& uv, const Eigen::Vector2d& centre) const;
  // The motion this attitude gives a feature at `uv`.
  Eigen::Vector2d motion(const Eigen::Vector2d& uv, const Eigen::Vector2d& centre) const;
};

// Fits e_j = (0, tilt) + roll * perp(uv_j - centre) to one image's residuals e_j of features at
// uv_j, by least squares with residuals beyond 3 robust sigmas (and 2 px) left out. Fewer than
// min_support residuals: no attitude (all zero).
ImageAttitude fitImageAttitude(const std::vector<Eigen::Vector2d>& uv,
                               const std::vector<Eigen::Vector2d>& residual,
                               const Eigen::Vector2d& centre, int min_support = 6);

}  // namespace tether::learning
