#pragma once
// Charts through gnuplot (Debian's gnuplot-nox): data files and a script written next to the
// PNG, then gnuplot run on the script. Charts are made by a real plotting tool, not by hand.

#include <string>
#include <utility>
#include <vector>

namespace tether::session {

struct Series {
  std::string title;
  std::vector<std::pair<double, double>> points;
  std::string style = "lines";  // gnuplot "with" clause, e.g. "points pt 7 ps 0.5"
};

struct Chart {
  std::string title, xlabel, ylabel;
  std::vector<Series> series;
  int width = 900, height = 600;
  bool equal_axes = false;
};

// Writes `png`, and its gnuplot script and data files into plot_data/ beside it. Returns false with
// *error set if gnuplot is missing or fails; reports never fail for want of a chart.
bool plotChart(const Chart& chart, const std::string& png, std::string* error);

}  // namespace tether::session
