#pragma once
// The kill campaign of `tether-bench faults kills`: tiny mapping sessions, each with one
// process killed outright (kill -9: the simulator, the base, the explorer, the logger or the
// launcher itself, chosen by the seed) at a random moment, then continued with
// `tether-session --resume`. Each resumed session's map is learned and scored with the demo
// experiment's test views, beside two uninterrupted sessions of the same seed (the second shows
// how much two unbroken runs differ).

#include <nlohmann/json.hpp>

#include "bench/suite_registry.h"

namespace tether::bench {

// `runs` (0: 20, or 5 with --quick) seeded kills; one JSON object: runs, completed,
// captures_lost, captures_duplicated, map_landmarks_ratio, exp_error_ratio (means over the
// runs; min/max beside), by_process, reference, and every run.
nlohmann::json runKillCampaign(const BenchOptions& opt, int runs = 0);

}  // namespace tether::bench
