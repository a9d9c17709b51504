#include "session/experiment_spec.h"

#include <stdexcept>

#include "common/angle.h"

namespace tether::session {

ExperimentKind parseExperimentKind(const std::string& name) {
  if (name == "exp1") return ExperimentKind::kExp1;
  if (name == "exp2") return ExperimentKind::kExp2;
  if (name == "walk") return ExperimentKind::kWalk;
  throw std::invalid_argument("unknown experiment '" + name + "' (expected exp1, exp2 or walk)");
}

std::string experimentName(ExperimentKind kind) {
  switch (kind) {
    case ExperimentKind::kExp1: return "exp1";
    case ExperimentKind::kExp2: return "exp2";
    case ExperimentKind::kWalk: return "walk";
  }
  return "?";
}

ExperimentSpec experimentSpec(ExperimentKind kind, bool quick, uint32_t seed) {
  ExperimentSpec s;
  s.kind = kind;
  s.seed = seed;
  s.quick = quick;
  switch (kind) {
    case ExperimentKind::kExp1:
      s.title = "Experiment 1 (paper 1.6.1): two rooms, 40 cm spacing, 1 heading";
      s.world = "two_rooms";
      s.spacing = quick ? 0.6 : 0.4;
      s.headings = 1;
      s.positions = quick ? 8 : 21;
      s.paper = {{"mean_cm", "mean error", 33.0, "cm"}};
      break;
    case ExperimentKind::kExp2:
    case ExperimentKind::kWalk:
      s.world = "lab";
      s.spacing = quick ? 0.5 : 0.25;
      s.headings = 4;
      // The paper evaluated the view along +y (its camera "pointed parallel to the positive y
      // axis").
      s.evaluated_heading = common::kPi / 2;
      if (kind == ExperimentKind::kExp2) {
        s.title = "Experiment 2 (paper 1.6.2): lab, 25 cm spacing, 4 headings";
        s.positions = quick ? 20 : 93;
        s.four_views = true;
        s.paper = {{"mean_cm", "mean error", 17.0, "cm"},
                   {"mean_x_cm", "mean |x| error", 7.7, "cm"},
                   {"mean_y_cm", "mean |y| error", 15.0, "cm"},
                   {"min_cm", "smallest error", 0.49, "cm"},
                   {"max_cm", "largest error", 76.0, "cm"},
                   {"rejected", "rejected (likelihood threshold)", 4.0, ""}};
      } else {
        s.title = "Random walk (paper 1.6.2.1): 7 random steps in the Experiment 2 map";
        s.positions = 0;
        s.walk_steps = 7;
        s.paper = {{"vision_end_cm", "vision end error", 17.5, "cm"},
                   {"odometry_end_cm", "odometry end error", 68.0, "cm"}};
      }
      break;
  }
  if (quick) s.title += " (quick)";
  return s;
}

}  // namespace tether::session
