// tether-learn: the learning stage as a program. Reads training images with their poses (a
// session directory, an LCM log of CAPTURE events, or a folder of images with poses.csv), learns
// the landmark map per viewing direction and writes the map file and a learning report.
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <iterator>
#include <nlohmann/json.hpp>
#include <string>

#include "common/angle.h"
#include "landmarks/map_file.h"
#include "learning/capture_log_reader.h"
#include "learning/learn_params_reader.h"
#include "learning/learning_report.h"
#include "learning/map_learner.h"
#include "learning/training_set.h"

#ifdef _OPENMP
#include <omp.h>
#endif

namespace fs = std::filesystem;
using namespace tether::learning;
using namespace tether::landmarks;

namespace {

// One-line progress bar on stderr, redrawn in place on a terminal; into a log file a line per
// 25 % instead.
class ProgressBar {
 public:
  explicit ProgressBar(bool enabled) : enabled_(enabled), tty_(::isatty(::fileno(stderr)) != 0) {}
  void operator()(const std::string& stage, size_t done, size_t total) {
    if (!enabled_ || total == 0) return;
    const int pct = static_cast<int>(100.0 * done / total);
    const int shown = tty_ ? pct : pct / 25 * 25;
    if (stage == stage_ && (shown == last_ || finished_)) return;
    stage_ = stage;
    last_ = shown;
    const int width = 30, fill = width * pct / 100;
    std::fprintf(stderr, "%s%-28s [%s%s] %3d%% (%zu/%zu)", tty_ ? "\r" : "", stage.c_str(),
                 std::string(fill, '#').c_str(), std::string(width - fill, '.').c_str(), pct, done,
                 total);
    finished_ = done == total;
    if (finished_ || !tty_) std::fputc('\n', stderr);
    std::fflush(stderr);
  }

 private:
  bool enabled_, tty_;
  std::string stage_;
  int last_ = -1;
  bool finished_ = false;
};

// The command line.
struct Options {
  std::string input, out, params_file, report_dir, calibration_file, channel = "CAPTURE", prefix;
  int heading = -1, threads = 0, world_headings = 4;
  double hfov_deg = 60.0;
  bool no_derotate = false, quiet = false;
  unsigned seed = 1;
};

void addOptions(CLI::App& app, Options* o) {
  app.add_option("input", o->input, "SESSION_DIR | LOG | IMAGES_DIR")->required();
  app.add_option("--out", o->out, "map file to write")->required();
  app.add_option("--heading", o->heading, "learn only this heading group (default: all)");
  app.add_option("--params", o->params_file, "YAML learning parameters (learning/README.md)");
  app.add_option("--calibration", o->calibration_file,
                 "calibration of the camera (tether-calibrate-camera): the images are undistorted "
                 "with it before learning, and the map records it");
  app.add_option("--hfov-deg", o->hfov_deg,
                 "horizontal field of view when the input does not give intrinsics")
      ->capture_default_str();
  app.add_option("--world-headings", o->world_headings,
                 "group by the nearest of N world headings when captures have no heading_id")
      ->capture_default_str();
  app.add_option("--channel", o->channel, "CAPTURE channel name in a log")->capture_default_str();
  app.add_option("--prefix", o->prefix, "channel prefix of the session that recorded the log");
  app.add_option("--report-dir", o->report_dir,
                 "report directory (default: MAP without extension + .report)");
  app.add_option("--seed", o->seed, "seed of the hyper-parameter search subsets (reported)")
      ->capture_default_str();
  app.add_option("--threads", o->threads, "worker threads (0: OpenMP default)");
  app.add_flag("--no-derotate", o->no_derotate,
               "learn raw (u, v) without turning observations to the group's reference heading");
  app.add_flag("--quiet", o->quiet, "no progress bar");
}

// The training images of the input (session directory, image folder or LCM log), undistorted
// with the calibration when one is given; *kind names the input's kind.
TrainingSet loadInput(const Options& o, ProgressBar& bar, std::string* kind) {
  TrainingSet set;
  auto loadBar = [&](size_t d, size_t t) { bar("loading", d, t); };
  if (fs::is_directory(o.input)) {
    if (fs::exists(fs::path(o.input) / "captures" / "index.csv")) {
      *kind = "session directory";
      set = loadSessionDir(o.input, loadBar);
    } else if (fs::exists(fs::path(o.input) / "poses.csv")) {
      *kind = "image folder";
      set = loadImagesDir(o.input, loadBar);
    } else {
      throw TrainingSetError("'" + o.input + "' has neither captures/index.csv nor poses.csv");
    }
  } else if (fs::is_regular_file(o.input)) {
    *kind = "LCM log";
    CaptureLogStats ls;
    set = loadCaptureLog(o.input, o.prefix + o.channel, &ls, loadBar);
    if (ls.bad > 0) {
      std::cerr << "tether-learn: skipped " << ls.bad << " of " << ls.events
                << " capture events (first: " << ls.first_error << ")\n";
    }
  } else {
    throw TrainingSetError("input '" + o.input + "' does not exist");
  }
  if (!o.calibration_file.empty()) {
    const auto cal = tether::common::loadCalibration(o.calibration_file);
    undistortTrainingSet(set, cal);
    std::cerr << "tether-learn: images undistorted with " << o.calibration_file << " ("
              << cal.source << ", " << cal.rms_px << " px RMS)\n";
  }
  return set;
}

// How the map was made: the input, the seed and the parameters given (defaults otherwise).
nlohmann::json provenanceOf(const Options& o, const LearnParams& params) {
  nlohmann::json provenance = {{"input", o.input}, {"seed", o.seed}, {"derotate", params.derotate}};
  if (!o.calibration_file.empty()) provenance["calibration_file"] = o.calibration_file;
  if (!o.params_file.empty()) {
    std::ifstream in(o.params_file);
    provenance["params_file"] = o.params_file;
    provenance["params_yaml"] = std::string(std::istreambuf_iterator<char>(in), {});
  }
  return provenance;
}

void printGroups(const std::vector<HeadingGroup>& groups) {
  for (const auto& g : groups) {
    std::cerr << "  heading " << g.heading_id << ": " << g.members.size() << " images, theta "
              << tether::common::rad2deg(g.reference_theta) << " deg (max deviation "
              << tether::common::rad2deg(g.max_deviation) << " deg)\n";
  }
}

void printLearned(const LearnResult& res, const LearnParams& params) {
  for (const auto& st : res.stats) {
    std::cerr << "  heading " << st.heading_id << ": " << st.bootstraps.size()
              << " bootstrap image(s) with " << st.candidates_bootstrap << " candidates ("
              << st.candidates_per_image << " per image), tracked " << st.tracked << ", kept "
              << st.kept << "; " << st.images_covered << " of " << st.images
              << " images seen by >= " << params.min_coverage << " tracked landmarks, "
              << st.unseen_images.size() << " by none\n";
  }
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "tether-learn: learn a visual landmark map (paper sec. 1.5) from training images taken at "
      "known poses. INPUT is a session directory (captures/index.csv), an LCM log with CAPTURE "
      "events, or a folder of images with poses.csv (file,x,y,theta[,heading_id]; see "
      "learning/README.md). Writes MAP and a report directory next to it."};
  Options o;
  addOptions(app, &o);
  CLI11_PARSE(app, argc, argv);

#ifdef _OPENMP
  if (o.threads > 0) omp_set_num_threads(o.threads);
#endif
  ProgressBar bar(!o.quiet);
  try {
    LearnParams params;
    if (!o.params_file.empty()) params = readLearnParams(o.params_file);
    params.seed = o.seed;
    if (o.no_derotate) params.derotate = false;

    const auto t0 = std::chrono::steady_clock::now();
    std::string kind;
    const TrainingSet set = loadInput(o, bar, &kind);
    CameraInfo camera = set.camera;
    const int w = set.images.front().image.cols, h = set.images.front().image.rows;
    if (!camera.valid()) camera = CameraInfo::fromHfov(w, h, tether::common::deg2rad(o.hfov_deg));
    const auto groups = groupByHeading(set.images, o.world_headings);
    std::cerr << "tether-learn: " << set.images.size() << " images (" << w << "x" << h << ") from "
              << kind << " '" << o.input << "', " << groups.size() << " heading group(s); fx "
              << camera.fx << " px; seed " << o.seed << "\n";
    printGroups(groups);

    const LearnResult res = learnMap(
        set, groups, camera, params,
        [&](const std::string& s, size_t d, size_t t) { bar(s, d, t); }, o.heading);
    const fs::path out_dir = fs::path(o.out).parent_path();
    if (!out_dir.empty()) fs::create_directories(out_dir);
    saveMap(res.map, o.out);
    std::string report_dir = o.report_dir;
    if (report_dir.empty()) {
      fs::path p(o.out);
      report_dir = (p.parent_path() / (p.stem().string() + ".report")).string();
    }
    const ReportFiles rep =
        writeLearningReport(res, set, report_dir, o.out, provenanceOf(o, params));
    for (const auto& wmsg : rep.warnings) std::cerr << "tether-learn: warning: " << wmsg << "\n";
    const double secs =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    printLearned(res, params);
    std::cerr << "tether-learn: wrote " << o.out << " (" << res.map.landmarkCount()
              << " landmarks; median LOO error " << medianCvErrorPx(res) << " px) and " << rep.json
              << " in " << secs << " s\n";
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "\ntether-learn: error: " << e.what() << "\n";
    return 1;
  }
}
