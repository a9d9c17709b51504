#pragma once
// Suites that run tether-experiment (experiments, error_sources): one run and the headline
// figures of its results.json under the keys the suites report.

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "bench/suite_registry.h"

namespace tether::bench {

// Runs `tether-experiment NAME --out OUT` with the options' seed, profile and --quick plus
// `extra` (command-line text); returns its results.json and sets *wall_s.
nlohmann::json runExperiment(const std::string& name, const std::filesystem::path& out,
                             const BenchOptions& opt, const std::string& extra, double* wall_s);

// m[key], or null when the results lack it.
nlohmann::json pick(const nlohmann::json& m, const char* key);

// The structure-based peer's figures (features_*, and tether's map size and learning time
// beside them) from an experiment's metrics into *out; nothing when it ran without the peer.
void peerFigures(const nlohmann::json& metrics, nlohmann::json* out);

// The walk's peer figures (the same EKF fed by the peer: features_fused_end_cm, ...) and
// both localizers' tallies over its stops into *out; the tallies only without the peer.
void walkPeerFigures(const nlohmann::json& metrics, nlohmann::json* out);

// Experiment 2's headline figures from its results.json (one view, four views, baselines).
nlohmann::json exp2Figures(const nlohmann::json& results, double wall_s);

}  // namespace tether::bench
