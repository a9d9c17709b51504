#include "learning/learning_report.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "common/angle.h"
#include "common/pose2.h"
#include "learning/landmark_tracker.h"
#include "localization/map_localizer.h"

namespace tether::learning {
namespace {

namespace fs = std::filesystem;

std::string runCapture(const std::string& cmd) {
  std::string out;
  FILE* f = popen(cmd.c_str(), "r");
  if (!f) return out;
  char buf[512];
  while (fgets(buf, sizeof buf, f)) out += buf;
  pclose(f);
  return out;
}

// Single quotes for a gnuplot string literal.
std::string gq(const std::string& s) {
  std::string o = "'";
  for (char c : s) o += (c == '\'') ? std::string("''") : std::string(1, c);
  return o + "'";
}

double spacingOf(const std::vector<Eigen::Vector2d>& p) {
  std::vector<double> nn;
  for (size_t i = 0; i < p.size(); ++i) {
    double b = std::numeric_limits<double>::infinity();
    for (size_t j = 0; j < p.size(); ++j)
      if (j != i && (p[i] - p[j]).norm() > 1e-9) b = std::min(b, (p[i] - p[j]).norm());
    if (std::isfinite(b)) nn.push_back(b);
  }
  if (nn.empty()) return 1.0;
  std::nth_element(nn.begin(), nn.begin() + nn.size() / 2, nn.end());
  return nn[nn.size() / 2];
}

}  // namespace

std::string gnuplotPngTerminal() {
  const std::string t = runCapture("gnuplot -e 'set terminal' 2>&1");
  if (t.find("pngcairo") != std::string::npos) return "pngcairo";
  if (t.find(" png ") != std::string::npos || t.find("\npng") != std::string::npos ||
      t.find("  png") != std::string::npos)
    return "png";
  return "";
}

double medianCvErrorPx(const LearnResult& result) {
  std::vector<double> all;
  for (const auto& st : result.stats)
    for (const auto& d : st.landmarks)
      if (d.kept) all.insert(all.end(), d.cv_errors.begin(), d.cv_errors.end());
  if (all.empty()) return std::numeric_limits<double>::quiet_NaN();
  std::nth_element(all.begin(), all.begin() + all.size() / 2, all.end());
  return all[all.size() / 2];
}

nlohmann::json learningSummary(const LearnResult& result) {
  nlohmann::json j;
  int cand = 0, tracked = 0, kept = 0, protos = 0;
  j["headings"] = nlohmann::json::array();
  for (const auto& st : result.stats) {
    nlohmann::json h;
    h["heading_id"] = st.heading_id;
    h["images"] = st.images;
    h["bootstrap_image"] = st.bootstrap;
    h["bootstrap_images"] = st.bootstraps;
    h["min_coverage"] = st.min_coverage;
    h["images_covered"] = st.images_covered;
    h["images_unseen"] = st.unseen_images.size();
    h["candidates_bootstrap"] = st.candidates_bootstrap;
    h["candidates_per_image"] = st.candidates_per_image;
    h["prototypes_tracked"] = st.prototypes;
    h["duplicate_tracks"] = st.duplicates;
    h["repetitive_candidates"] = st.repetitive;
    h["tracked"] = st.tracked;
    h["images_levelled"] = st.images_levelled;
    h["median_attitude_shift_px"] = st.median_attitude_shift_px;
    h["kept"] = st.kept;
    h["max_heading_deviation_deg"] = st.max_heading_deviation * 180.0 / M_PI;
    h["seconds"] = {{"attention", st.seconds_attention},
                    {"tracking", st.seconds_tracking},
                    {"models", st.seconds_models}};
    nlohmann::json ls = nlohmann::json::array();
    for (const auto& d : st.landmarks) {
      nlohmann::json l = {{"id", d.id},
                          {"track_length", d.track_length},
                          {"outliers", d.outliers},
                          {"used", d.used},
                          {"kept", d.kept},
                          {"cv_rms_px", d.cv_rms_px},
                          {"cv_pose_rms_m", d.cv_pose_rms_m}};
      if (d.id >= 0 && d.id < static_cast<int>(st.tracks.size()) &&
          st.tracks[d.id].bootstrap >= 0) {
        l["bootstrap_image"] = st.members[st.tracks[d.id].bootstrap];
      }
      if (d.sigma > 0) {
        l["sigma_m"] = d.sigma;
        l["lambda"] = d.lambda;
      }
      if (!d.kept) l["reason"] = d.reason;
      ls.push_back(l);
    }
    h["landmarks"] = ls;
    j["headings"].push_back(h);
    cand += st.candidates_bootstrap;
    protos += st.prototypes;
    tracked += st.tracked;
    kept += st.kept;
  }
  j["candidates"] = cand;
  j["prototypes_tracked"] = protos;
  j["tracked"] = tracked;
  j["kept"] = kept;
  const double med = medianCvErrorPx(result);
  j["median_cv_px"] = std::isfinite(med) ? nlohmann::json(med) : nlohmann::json(nullptr);
  return j;
}

cv::Mat trackMosaic(const HeadingStats& st, int track_id, const TrainingSet& set, int patch_half,
                    int scale) {
  const Track& t = st.tracks.at(track_id);
  std::vector<Eigen::Vector2d> poses;
  for (int m : st.members) poses.push_back(set.images[m].pose.translation());
  Eigen::Vector2d lo(std::numeric_limits<double>::infinity(),
                     std::numeric_limits<double>::infinity());
  Eigen::Vector2d hi = -lo;
  for (const auto& p : poses) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  double spacing = spacingOf(poses);
  // At most ~40 cells a side keeps the picture readable.
  spacing = std::max(spacing, std::max(hi.x() - lo.x(), hi.y() - lo.y()) / 40.0);
  const int side = (2 * patch_half + 1) * scale, cell = side + 4;
  const int cols = static_cast<int>(std::lround((hi.x() - lo.x()) / spacing)) + 1;
  const int rows = static_cast<int>(std::lround((hi.y() - lo.y()) / spacing)) + 1;
  cv::Mat canvas(rows * cell + 4, cols * cell + 4, CV_8UC3, cv::Scalar(255, 255, 255));
  auto cellOf = [&](const Eigen::Vector2d& p) {
    const int c = static_cast<int>(std::lround((p.x() - lo.x()) / spacing));
    const int r = static_cast<int>(std::lround((hi.y() - p.y()) / spacing));
    return cv::Point(2 + c * cell + 2, 2 + r * cell + 2);
  };
  for (const auto& p : poses) {
    const cv::Point o = cellOf(p);
    cv::circle(canvas, o + cv::Point(side / 2, side / 2), 2, cv::Scalar(160, 160, 160), -1);
  }
  for (size_t k = 0; k < t.observations.size(); ++k) {
    const TrackObservation& ob = t.observations[k];
    const cv::Mat patch = extractPatch(set.images[st.members[ob.image]].image, ob.uv, patch_half);
    cv::Mat big, bgr;
    cv::resize(patch, big, cv::Size(side, side), 0, 0, cv::INTER_NEAREST);
    cv::cvtColor(big, bgr, cv::COLOR_GRAY2BGR);
    const cv::Point o = cellOf(poses[ob.image]);
    bgr.copyTo(canvas(cv::Rect(o.x, o.y, side, side)));
    if (k == 0)
      cv::rectangle(canvas, cv::Rect(o.x - 2, o.y - 2, side + 4, side + 4), {0, 0, 255}, 2);
  }
  return canvas;
}

std::vector<std::string> blindSpotWarnings(const LearnResult& result, const TrainingSet& set) {
  std::vector<std::string> out;
  for (const auto& st : result.stats) {
    const size_t n = st.unseen_images.size();
    if (n == 0 || n < std::max<size_t>(3, static_cast<size_t>(0.05 * st.images))) continue;
    double x0 = 1e18, x1 = -1e18, y0 = 1e18, y1 = -1e18, sx = 0.0, sy = 0.0;
    for (int i : st.unseen_images) {
      const common::Pose2& p = set.images[i].pose;
      x0 = std::min(x0, p.x), x1 = std::max(x1, p.x), y0 = std::min(y0, p.y),
      y1 = std::max(y1, p.y);
      sx += std::cos(p.theta), sy += std::sin(p.theta);
    }
    const int deg = static_cast<int>(std::lround(common::rad2deg(std::atan2(sy, sx))));
    char text[320];
    std::snprintf(text, sizeof text,
                  "heading %d (looking %d deg): %zu of %d training images see no tracked landmark "
                  "(x %.2f to %.2f m, y %.2f to %.2f m: a blank or too near wall ahead?); the map "
                  "cannot place a robot there looking that way",
                  st.heading_id, deg, n, st.images, x0, x1, y0, y1);
    out.emplace_back(text);
  }
  return out;
}

namespace {

// The landmark the report shows: most observations among the kept ones, else the longest track.
struct ShownLandmark {
  int heading = -1;  // index into result.stats (-1: none)
  int id = -1;
  bool kept = false;
};

ShownLandmark chooseShownLandmark(const LearnResult& result) {
  ShownLandmark s;
  int best = -1;
  for (size_t h = 0; h < result.stats.size(); ++h) {
    for (const auto& d : result.stats[h].landmarks) {
      const bool better = (d.kept && !s.kept) || (d.kept == s.kept && d.track_length > best);
      if (better) {
        s.heading = static_cast<int>(h);
        s.id = d.id;
        best = d.track_length;
        s.kept = d.kept;
      }
    }
  }
  return s;
}

// Where each group's unseen images were taken, into the summary's headings.
void addUnseenPositions(const LearnResult& result, const TrainingSet& set, nlohmann::json* j) {
  for (size_t h = 0; h < result.stats.size(); ++h) {
    nlohmann::json at = nlohmann::json::array();
    for (int i : result.stats[h].unseen_images)
      at.push_back({set.images[i].pose.x, set.images[i].pose.y});
    (*j)["headings"][h]["images_unseen_at"] = at;
  }
}

// Histograms of the per-observation LOO errors of kept landmarks, and of all tracked ones:
// their data file, and their plot into gnuplot script `g`. Returns the picture's path.
std::string plotErrorHistograms(const LearnResult& result, const std::string& dir,
                                const std::string& term, std::ostream& g) {
  std::vector<double> kept_err, all_rms;
  for (const auto& st : result.stats)
    for (const auto& d : st.landmarks) {
      if (d.kept) kept_err.insert(kept_err.end(), d.cv_errors.begin(), d.cv_errors.end());
      if (d.used > 0) all_rms.push_back(d.cv_rms_px);
    }
  const std::string hist_dat = (fs::path(dir) / "cv_errors.dat").string();
  {
    std::ofstream o(hist_dat);
    o << "# LOO error |e_i| (px) of every observation of the kept landmarks\n";
    for (double e : kept_err) o << e << "\n";
    o << "\n\n# sqrt(trace C) (px) of every modelled landmark\n";
    for (double e : all_rms) o << e << "\n";
  }
  double top = 1.0;
  if (!kept_err.empty()) {
    std::vector<double> s = kept_err;
    std::sort(s.begin(), s.end());
    top = std::max(1.0, s[std::min(s.size() - 1, static_cast<size_t>(0.99 * s.size()))]);
  }
  const double bin = top / 30.0;
  const std::string hist_png = (fs::path(dir) / "cv_histogram.png").string();
  g << "set terminal " << term << " size 900,450\n";
  g << "set output " << gq(hist_png) << "\n";
  g << "set multiplot layout 1,2 title 'Leave-one-out cross-validation errors'\n";
  g << "bin=" << bin << "\nset boxwidth bin\nset style fill solid 0.6\n";
  g << "set xlabel 'LOO error |e_i| (px)'\nset ylabel 'observations'\nset xrange [0:" << top
    << "]\n";
  if (!kept_err.empty()) {
    g << "plot " << gq(hist_dat)
      << " index 0 using (bin*(floor($1/bin)+0.5)):(1.0) smooth frequency with boxes"
         " title 'kept landmarks'\n";
  } else {
    g << "set label 'no kept landmark' at graph 0.3,0.5\nplot 2 notitle\n";
  }
  g << "set xlabel 'sqrt(trace C) per landmark (px)'\nset ylabel 'landmarks'\nset autoscale x\n";
  const double bin2 = std::max(
      0.1, (all_rms.empty() ? 1.0 : *std::max_element(all_rms.begin(), all_rms.end())) / 25.0);
  g << "bin2=" << bin2 << "\nset boxwidth bin2\n";
  if (!all_rms.empty()) {
    g << "plot " << gq(hist_dat)
      << " index 1 using (bin2*(floor($1/bin2)+0.5)):(1.0) smooth frequency with boxes"
         " title 'modelled landmarks'\n";
  } else {
    g << "plot 2 notitle\n";
  }
  g << "unset multiplot\n";
  return hist_png;
}

// The landmark model `lm` of group `hm`: predicted u and v over the pose space with the
// observations on top; its data files, and its plot into `g`. Returns the picture's path.
std::string plotLandmarkModel(const landmarks::HeadingMap& hm, const landmarks::LandmarkModel& lm,
                              const std::string& dir, const std::string& term, std::ostream& g) {
  const std::string grid = (fs::path(dir) / "model_grid.dat").string();
  const std::string obs = (fs::path(dir) / "model_obs.dat").string();
  {
    std::ofstream o(grid);
    o << "# x y u v (model at the reference heading)\n";
    const int N = 60;
    const landmarks::PoseBounds& b = hm.bounds;
    for (int iy = 0; iy < N; ++iy) {
      for (int ix = 0; ix < N; ++ix) {
        const double x = b.x_min + (b.x_max - b.x_min) * ix / (N - 1);
        const double y = b.y_min + (b.y_max - b.y_min) * iy / (N - 1);
        const Eigen::Vector2d uv = lm.predict(x, y);
        o << x << " " << y << " " << uv.x() << " " << uv.y() << "\n";
      }
      o << "\n";
    }
    std::ofstream ob(obs);
    ob << "# x y of the observations used\n";
    for (int r = 0; r < lm.rbf.size(); ++r)
      ob << lm.rbf.centres()(r, 0) << " " << lm.rbf.centres()(r, 1) << "\n";
  }
  const std::string model_png = (fs::path(dir) / "model.png").string();
  g << "set terminal " << term << " size 1100,500\nset output " << gq(model_png) << "\n";
  g << "set multiplot layout 1,2 title 'Landmark " << lm.id << " (heading " << hm.heading_id
    << "): model f(x, y), sigma " << lm.rbf.sigma() << " m, lambda " << lm.rbf.lambda()
    << ", C rms " << lm.cvRmsPx() << " px'\n";
  g << "set xlabel 'x (m)'\nset ylabel 'y (m)'\nset size ratio -1\nunset key\n"
       "set autoscale\nset palette rgb 33,13,10\n";
  g << "set title 'u (px)'\nplot " << gq(grid) << " using 1:2:3 with image, " << gq(obs)
    << " using 1:2 with points pt 7 ps 0.4 lc rgb 'black'\n";
  g << "set title 'v (px)'\nplot " << gq(grid) << " using 1:2:4 with image, " << gq(obs)
    << " using 1:2 with points pt 7 ps 0.4 lc rgb 'black'\n";
  g << "unset multiplot\n";
  return model_png;
}

// Where the map can localize: per heading group with landmarks, the landmarks the localizer
// expects in view over the group's training area (MapLocalizer::expectedInView); its data
// file, and its plot into `g`. Returns the picture's path (empty: no group has landmarks).
std::string plotCoverage(const landmarks::LandmarkMap& map, const std::string& dir,
                         const std::string& term, std::ostream& g) {
  std::vector<const landmarks::HeadingMap*> groups;
  for (const auto& hm : map.headings)
    if (!hm.landmarks.empty()) groups.push_back(&hm);
  if (groups.empty()) return "";
  const localization::MapLocalizer localizer(map);
  const std::string cov = (fs::path(dir) / "coverage.dat").string();
  {
    std::ofstream o(cov);
    o << "# per heading group (one index each): x y landmarks expected in view\n";
    const int N = 40;
    for (const landmarks::HeadingMap* hm : groups) {
      const landmarks::PoseBounds& b = hm->bounds;
      for (int iy = 0; iy < N; ++iy) {
        for (int ix = 0; ix < N; ++ix) {
          const double x = b.x_min + (b.x_max - b.x_min) * ix / (N - 1);
          const double y = b.y_min + (b.y_max - b.y_min) * iy / (N - 1);
          o << x << " " << y << " "
            << localizer.expectedInView(common::Pose2(x, y, hm->reference_theta)) << "\n";
        }
        o << "\n";
      }
      o << "\n";
    }
  }
  const std::string cov_png = (fs::path(dir) / "coverage.png").string();
  g << "set terminal " << term << " size " << 450 * groups.size() << ",470\nset output "
    << gq(cov_png) << "\n";
  g << "set multiplot layout 1," << groups.size()
    << " title 'Map coverage: landmarks expected in view (under 5: a view is rejected)'\n";
  g << "set xlabel 'x (m)'\nset ylabel 'y (m)'\nset size ratio -1\nunset key\nset autoscale\n"
       "set cbrange [0:30]\nset palette defined (0 'red', 5 'yellow', 30 'green')\n";
  for (size_t k = 0; k < groups.size(); ++k) {
    g << "set title 'heading " << groups[k]->heading_id << " ("
      << static_cast<int>(std::lround(common::rad2deg(groups[k]->reference_theta)))
      << " deg): " << groups[k]->landmarks.size() << " landmarks'\n";
    g << "plot " << gq(cov) << " index " << k << " using 1:2:3 with image\n";
  }
  g << "unset multiplot\n";
  return cov_png;
}

// The gnuplot pictures of the report: histograms, the shown landmark's model, coverage.
void plotReport(const LearnResult& result, const ShownLandmark& shown, const std::string& dir,
                ReportFiles* files) {
  const std::string term = gnuplotPngTerminal();
  if (term.empty()) {
    files->warnings.push_back("gnuplot not found: no histogram or model plots");
    return;
  }
  const std::string gp = (fs::path(dir) / "plots.gp").string();
  std::ofstream g(gp);
  files->images.push_back(plotErrorHistograms(result, dir, term, g));
  if (shown.heading >= 0 && shown.kept) {
    const landmarks::HeadingMap& hm = result.map.headings[shown.heading];
    const landmarks::LandmarkModel* lm = nullptr;
    for (const auto& l : hm.landmarks)
      if (l.id == shown.id) lm = &l;
    if (lm) files->images.push_back(plotLandmarkModel(hm, *lm, dir, term, g));
  }
  const std::string coverage = plotCoverage(result.map, dir, term, g);
  if (!coverage.empty()) files->images.push_back(coverage);
  g.close();
  const int rc = std::system(("gnuplot " + gq(gp) + " > /dev/null 2>&1").c_str());
  if (rc != 0) files->warnings.push_back("gnuplot failed on " + gp);
}

}  // namespace

ReportFiles writeLearningReport(const LearnResult& result, const TrainingSet& set,
                                const std::string& dir, const std::string& map_file,
                                const nlohmann::json& provenance) {
  ReportFiles files;
  fs::create_directories(dir);
  nlohmann::json j = learningSummary(result);
  j["map_file"] = map_file;
  files.warnings = blindSpotWarnings(result, set);
  addUnseenPositions(result, set, &j);
  const ShownLandmark shown = chooseShownLandmark(result);
  if (shown.heading >= 0) {
    const HeadingStats& st = result.stats[shown.heading];
    const std::string mosaic = (fs::path(dir) / "mosaic.png").string();
    cv::imwrite(mosaic, trackMosaic(st, shown.id, set, result.map.tracking.patch_half));
    files.images.push_back(mosaic);
    j["shown_landmark"] = {{"heading_id", st.heading_id}, {"id", shown.id}, {"kept", shown.kept}};
  }
  plotReport(result, shown, dir, &files);
  j["images"] = files.images;
  j["warnings"] = files.warnings;
  j.update(provenance);
  files.json = (fs::path(dir) / "report.json").string();
  std::ofstream(files.json) << j.dump(2) << "\n";
  return files;
}

}  // namespace tether::learning
