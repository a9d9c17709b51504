#include "experiments/experiment_spec.h"

#include <stdexcept>

#include "common/angle.h"

namespace tether::experiments {

ExperimentKind parseExperimentKind(const std::string& name) {
  if (name == "exp1") return ExperimentKind::kExp1;
  if (name == "exp2") return ExperimentKind::kExp2;
  if (name == "walk") return ExperimentKind::kWalk;
  if (name == "demo") return ExperimentKind::kDemo;
  throw std::invalid_argument("unknown experiment '" + name +
                              "' (expected exp1, exp2, walk or demo)");
}

std::string experimentName(ExperimentKind kind) {
  switch (kind) {
    case ExperimentKind::kExp1:
      return "exp1";
    case ExperimentKind::kExp2:
      return "exp2";
    case ExperimentKind::kWalk:
      return "walk";
    case ExperimentKind::kDemo:
      return "demo";
  }
  return "?";
}

const PaperFigure* paperFigure(const ExperimentSpec& spec, const std::string& key) {
  for (const auto& f : spec.paper) {
    if (f.key == key) return &f;
  }
  return nullptr;
}

ExperimentSpec experimentSpec(ExperimentKind kind, bool quick, uint32_t seed,
                              const std::string& world) {
  ExperimentSpec s;
  s.kind = kind;
  s.seed = seed;
  s.quick = quick;
  switch (kind) {
    case ExperimentKind::kExp1:
      s.title = "Experiment 1 (paper 1.6.1): two rooms, 40 cm spacing, 4 headings, +y evaluated";
      // Quick: the small `tiny` world, mapped in about 20 s (two_rooms takes minutes).
      s.world = quick ? "tiny" : "two_rooms";
      s.spacing = quick ? 0.15 : 0.4;
      // The paper does not say where its camera looked. One "forward" heading alternates lane
      // by lane, leaving each viewing direction with lanes 80 cm apart, too sparse for the
      // learner to track landmarks across: capture four, evaluate one (as Experiment 2).
      s.headings = 4;
      s.evaluated_heading = common::kPi / 2;
      s.four_views = true;  // beyond the paper, as in Experiment 2
      s.positions = quick ? 8 : 21;
      s.paper = {{"mean_cm", "mean error", 33.0, "cm"}};
      s.paper_positions = 21;
      break;
    case ExperimentKind::kExp2:
    case ExperimentKind::kWalk:
    case ExperimentKind::kDemo:
      // Quick: the small `tiny` world at 20 cm, mapped in about 45 s (the lab takes many
      // minutes; coarser spacing there leaves too few landmarks for the learner).
      s.world = quick ? "tiny" : "open_lab";
      s.spacing = quick ? 0.2 : 0.25;
      s.headings = 4;
      // The paper evaluated the view along +y (its camera "pointed parallel to the positive y
      // axis").
      s.evaluated_heading = common::kPi / 2;
      if (kind == ExperimentKind::kExp2 || kind == ExperimentKind::kDemo) {
        s.title = kind == ExperimentKind::kDemo
                      ? "Demo: Experiment 2's evaluation (paper 1.6.2) on the session's map"
                      : "Experiment 2 (paper 1.6.2): one large room, 25 cm spacing, 4 headings";
        s.positions = quick || kind == ExperimentKind::kDemo ? 20 : 93;
        s.four_views = true;
        s.paper_positions = 93;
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
  const bool other_world = !world.empty() && world != s.world;
  if (other_world) s.world = world;
  if (quick) {
    s.title += " (quick: world " + s.world + ", " +
               std::to_string(static_cast<int>(100 * s.spacing + 0.5)) + " cm)";
    s.session_speed = 40.0;
  } else if (other_world) {
    s.title += " (world " + s.world + ")";
  }
  return s;
}

}  // namespace tether::experiments
