// Suite `mrclam`: localisation accuracy on a real MRCLAM dataset (issue 10): per robot the
// position RMSE of odometry only, the virtual tether (mean over base robots), landmarks and the
// cooperative EKF, with gate rejections; plus the means. Argument: the dataset directory
// (default ../shared/data/mrclam/Dataset7, relative to the current directory, i.e. the
// repository root). --quick evaluates the first 120 s only.
#include <filesystem>
#include <iostream>

#include "bench/suite_registry.h"
#include "datasets/mrclam_dataset.h"
#include "datasets/mrclam_evaluation.h"
#include "datasets/mrclam_json.h"

namespace tether::bench {
namespace {

nlohmann::json runMrclam(const BenchOptions& opt) {
  const std::string dir = opt.args.empty() ? "../shared/data/mrclam/Dataset7" : opt.args.front();
  if (!std::filesystem::is_directory(dir)) {
    throw std::runtime_error("mrclam: dataset directory '" + dir +
                             "' not found (run from the repository root or pass the directory)");
  }
  datasets::MrclamLoadOptions lo;
  if (opt.quick) lo.duration_s = 120.0;
  std::cerr << "mrclam: loading " << dir << (opt.quick ? " (first 120 s)" : "") << "\n";
  const datasets::MrclamDataset ds = datasets::loadMrclam(dir, lo);
  std::cerr << "mrclam: evaluating " << ds.numRobots() << " robots\n";
  nlohmann::json out = datasets::evaluationJson(datasets::evaluateMrclam(ds));
  out["dataset"] = dir;
  return out;
}

const bool registered = registerSuite(
    "mrclam", "MRCLAM real data: position RMSE of odometry, tether, landmarks, cooperative EKF",
    runMrclam);

}  // namespace
}  // namespace tether::bench
