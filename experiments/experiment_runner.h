#pragma once
// One experiment from mapping session to table: prepareMap (experiment_mapping.h), then the
// evaluation at random positions (exp1, exp2) or the random walk, then results.md, results.json
// and the figures in the output directory.

#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "experiments/experiment_mapping.h"
#include "experiments/experiment_spec.h"

namespace tether::experiments {

struct ExperimentOptions {
  ExperimentSpec spec;
  std::string out_dir;
  std::string session_dir;        // an existing session to reuse; empty: record OUT/session
  std::string map_file;           // an existing map to reuse; empty: learn into OUT/map.tlm
  std::string bin_dir;            // where tether-session is; empty: this program's directory
  std::string learn_params_file;  // YAML learning parameters; empty: the defaults
  std::function<void(const std::string&)> log;  // progress lines (stderr in the program)
};

struct ExperimentOutcome {
  nlohmann::json results;          // what results.json holds
  nlohmann::json metrics;          // the headline numbers (results["metrics"])
  std::string markdown;            // what results.md holds
  std::vector<std::string> files;  // written, absolute or relative to the working directory
};

ExperimentOutcome runExperiment(const ExperimentOptions& options);

// The evaluation half on an already mapped environment (used by runExperiment and by tests).
// `session_dir` and `map_file` only label the report.
ExperimentOutcome evaluateExperiment(const ExperimentSpec& spec, const MappedEnvironment& env,
                                     const std::string& out_dir, const std::string& session_dir,
                                     const std::string& map_file,
                                     const std::function<void(const std::string&)>& log = {});

}  // namespace tether::experiments
