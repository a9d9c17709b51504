#pragma once
// What each of the paper's experiments (§1.6) is: the mapping session it needs, how many test
// positions it evaluates and how, and the numbers the paper reports for it. One place for every
// experiment constant, so that the program, the tests and tether-bench agree.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "localization/localizer_params.h"
#include "sim/sensor_profile.h"

namespace tether::experiments {

// kDemo: Experiment 2's evaluation, reduced, on any session (scripts/demo runs it after its own
// mapping session).
enum class ExperimentKind { kExp1, kExp2, kWalk, kDemo };

// "exp1" | "exp2" | "walk" | "demo"; throws std::invalid_argument naming the value otherwise.
ExperimentKind parseExperimentKind(const std::string& name);
std::string experimentName(ExperimentKind kind);

// One number the paper reports, for the table beside ours.
struct PaperFigure {
  std::string key;    // our results key, e.g. "mean_cm"
  std::string label;  // e.g. "mean error"
  double value = 0.0;
  std::string unit;  // "cm", "" (counts)
};

struct ExperimentSpec {
  ExperimentKind kind = ExperimentKind::kExp1;
  std::string title;  // e.g. "Experiment 1 (paper 1.6.1): two rooms, 40 cm, 1 heading"
  // The mapping session.
  std::string world = "two_rooms";
  double spacing = 0.4;  // m
  int headings = 1;      // 1 or 4
  double session_speed = 30.0;
  // Evaluation.
  int positions = 21;       // random test positions (exp1, exp2)
  int walk_steps = 7;       // random steps (walk)
  double clearance = 0.35;  // m, test positions and walk steps keep this from obstacles
  // World heading (rad) of the one view evaluated; nullopt: a heading group of the map drawn at
  // random per position (exp1's single-heading map has the directions of travel).
  std::optional<double> evaluated_heading;
  bool four_views = false;          // also fuse the four orthogonal views at each position
  double heading_jitter_deg = 1.5;  // robot's heading error when it turns to a view, sigma
  uint32_t seed = 1;                // positions, rendering noise, the walk; reported
  sim::SensorProfile profile = sim::SensorProfile::kRealistic;  // of every simulated sensor
  std::vector<std::string> sensors_off;  // error sources switched off on top of the profile
  // The scene the test views and the walk see (sim/scene_variants.h): "mapped" is the one the
  // mapping session saw, "changed" has other lights, people, a moved box and a new poster.
  std::string scene = "mapped";
  std::string views_dir;  // write every test view here (empty: not written)
  // The localizer's parameters: the defaults unless read from localizer_params_file (reported).
  localization::LocalizerParams localizer;
  std::string localizer_params_file;
  bool quick = false;
  // Also build the structure-based peer's map (features/) and localize view 0 with it.
  bool peer = true;
  std::vector<PaperFigure> paper;
  int paper_positions = 0;  // how many positions the paper evaluated (0: not a position test)
};

// The paper's figure of that key in spec.paper; nullptr if the paper gives none.
const PaperFigure* paperFigure(const ExperimentSpec& spec, const std::string& key);

// The specification of `kind`; `quick` gives the reduced version (coarser spacing, fewer
// positions) that runs in about a minute after its mapping session. A non-empty `world` maps
// that world instead of the experiment's own (named in the title).
ExperimentSpec experimentSpec(ExperimentKind kind, bool quick, uint32_t seed = 1,
                              const std::string& world = "");

}  // namespace tether::experiments
