#include "datasets/mrclam_report.h"

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <sstream>
#include <stdexcept>

namespace tether::datasets {

std::string markdownReport(const MrclamEvalResult& r) {
  std::ostringstream o;
  o << std::fixed;
  o << "# MRCLAM evaluation\n\n";
  o << std::setprecision(1) << "Duration " << r.duration_s << " s from utime " << r.start_utime
    << "; every estimate starts at the ground-truth pose at that time. Misread barcodes dropped: "
    << r.misreads << ".\n\n";
  o << std::setprecision(4) << "Measurement noise (from residuals against ground truth, "
    << r.measurement.samples << " measurements): range sigma " << r.measurement.range_sigma_m
    << " m + " << r.measurement.range_sigma_per_m << " x range (median residual "
    << r.measurement.range_bias_m << " m), bearing sigma " << r.measurement.bearing_sigma_rad
    << " rad (median residual " << r.measurement.bearing_bias_rad
    << " rad); consecutive residuals correlate (rho range " << r.measurement.range_correlation
    << ", bearing " << r.measurement.bearing_correlation << "), so the sigmas are inflated by "
    << r.measurement.range_inflation << " and " << r.measurement.bearing_inflation << ".\n\n";
  o << std::scientific << std::setprecision(2)
    << "Odometry noise (fitted, variance per m / per rad): forward " << r.odometry.forward_per_m
    << " m^2/m + " << r.odometry.forward_per_rad << " m^2/rad, lateral " << r.odometry.lateral_per_m
    << " m^2/m, heading " << r.odometry.heading_per_m << " rad^2/m + " << r.odometry.heading_per_rad
    << " rad^2/rad.\n\n"
    << std::fixed;
  o << "Position RMSE (m) / heading RMSE (rad); NEES is the mean 3-dof pose NEES (3 if "
       "consistent), in brackets the fraction of samples within the 95% chi-square bound. "
       "(b) is the mean over the choices of base robot.\n\n";
  o << "| robot | (a) odometry | (b) tether | (c) landmarks | (d) cooperative | NEES (b) | "
       "NEES (c) | NEES (d) | rejected (b/c/d) |\n";
  o << "|---|---|---|---|---|---|---|---|---|\n";
  auto cell = [&](const MethodErrors& m) {
    std::ostringstream c;
    c << std::fixed << std::setprecision(3) << m.position_rmse_m << " / " << m.heading_rmse_rad;
    return c.str();
  };
  auto nees = [&](const MethodErrors& m) {
    std::ostringstream c;
    c << std::fixed << std::setprecision(2) << m.mean_nees << " (" << std::setprecision(2)
      << m.nees_within_95 << ")";
    return c.str();
  };
  for (const auto& rr : r.robots) {
    o << "| " << rr.name << " | " << cell(rr.odometry) << " | " << cell(rr.tether_mean) << " | "
      << cell(rr.landmark) << " | " << cell(rr.cooperative) << " | " << nees(rr.tether_mean)
      << " | " << nees(rr.landmark) << " | " << nees(rr.cooperative) << " | "
      << rr.tether_mean.counts.rejected << " / " << rr.landmark.counts.rejected << " / "
      << rr.cooperative.counts.rejected << " |\n";
  }
  o << "\n## (b) virtual tether, per base robot\n\nPosition RMSE (m) of the robot in the row with "
       "the robot in the column as the known base; accepted/rejected observations.\n\n| robot |";
  for (const auto& rr : r.robots) o << " base " << rr.name << " |";
  o << "\n|---|";
  for (size_t k = 0; k < r.robots.size(); ++k) o << "---|";
  o << "\n";
  for (const auto& rr : r.robots) {
    o << "| " << rr.name << " |";
    for (const auto& t : rr.tether_by_base) {
      if (!t) {
        o << " - |";
      } else {
        o << " " << std::setprecision(3) << t->position_rmse_m << " (" << t->counts.accepted << "/"
          << t->counts.rejected << ") |";
      }
    }
    o << "\n";
  }
  return o.str();
}

std::string plotTrajectories(const MrclamEvalResult& r, const std::string& out_dir) {
  namespace fs = std::filesystem;
  fs::create_directories(out_dir);
  const std::string name = r.robots.at(r.plot_robot).name;
  const fs::path dat = fs::path(out_dir) / ("trajectories_" + name + ".dat");
  const fs::path png = fs::path(out_dir) / ("trajectories_" + name + ".png");
  {
    std::ofstream f(dat);
    if (!f) throw std::runtime_error(dat.string() + ": cannot write");
    f << "# t truth_x truth_y odo_x odo_y tether_x tether_y landmark_x landmark_y coop_x coop_y\n";
    for (const auto& s : r.trajectory) {
      f << s.t << " " << s.truth.x << " " << s.truth.y << " " << s.odometry.x << " " << s.odometry.y
        << " " << s.tether.x << " " << s.tether.y << " " << s.landmark.x << " " << s.landmark.y
        << " " << s.cooperative.x << " " << s.cooperative.y << "\n";
    }
  }
  const fs::path gp = fs::path(out_dir) / ("trajectories_" + name + ".gp");
  {
    std::ofstream f(gp);
    f << "set terminal pngcairo size 1200,900\n"
      << "set output '" << png.string() << "'\n"
      << "set title 'MRCLAM " << name << ": ground truth and estimates'\n"
      << "set xlabel 'x (m)'\nset ylabel 'y (m)'\nset size ratio -1\nset key outside right\n"
      << "plot '" << dat.string() << "' u 2:3 w l lw 2 lc rgb 'black' t 'truth', "
      << "'' u 4:5 w l lc rgb 'red' t 'odometry', "
      << "'' u 6:7 w l lc rgb 'blue' t 'tether (base " << r.robots.at(r.plot_tether_base).name
      << ")', '' u 8:9 w l lc rgb 'dark-green' t 'landmarks', "
      << "'' u 10:11 w l lc rgb 'orange' t 'cooperative'\n";
  }
  const std::string cmd = "gnuplot '" + gp.string() + "' 2>&1";
  FILE* p = popen(cmd.c_str(), "r");
  if (!p) throw std::runtime_error("cannot run gnuplot");
  std::string output;
  char buf[256];
  while (fgets(buf, sizeof buf, p)) output += buf;
  const int rc = pclose(p);
  if (rc != 0 || !fs::exists(png)) {
    throw std::runtime_error("gnuplot failed on " + gp.string() + ": " + output);
  }
  return png.string();
}

}  // namespace tether::datasets
