#pragma once
// The few lines `scripts/demo` ends with, for a person rather than a program: what was mapped
// and how well the tether placed the captures, what the map holds, how single images localized
// with it, and which pictures to open. The numbers are the session's summary.json and the
// experiment's metrics (results.json keeps everything).

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace tether::experiments {

// `session` is the session's summary.json, `metrics` the demo's metrics, `files` what the
// experiment wrote; `session_dir` names the session's own pictures.
std::string demoSummary(const nlohmann::json& session, const nlohmann::json& metrics,
                        const std::string& session_dir, const std::vector<std::string>& files);

}  // namespace tether::experiments
