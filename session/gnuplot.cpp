#include "session/gnuplot.h"

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>

namespace tether::session {

namespace {
std::string quote(const std::string& s) {
  std::string out = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  return out + "\"";
}

// pngcairo draws nicer antialiased charts; plain png is the fallback in gnuplot-nox builds.
std::string pngTerminal() {
  static const std::string term = [] {
    FILE* p = ::popen("gnuplot -e 'set terminal' 2>&1", "r");
    if (!p) return std::string("png");
    std::string all;
    char buf[512];
    while (std::fgets(buf, sizeof buf, p)) all += buf;
    ::pclose(p);
    return all.find("pngcairo") != std::string::npos ? std::string("pngcairo") : std::string("png");
  }();
  return term;
}
}  // namespace

bool plotChart(const Chart& chart, const std::string& png, std::string* error) {
  // Script and data go to plot_data/ beside the PNG, so the chart can be redrawn or restyled.
  const std::filesystem::path dir = std::filesystem::path(png).parent_path() / "plot_data";
  std::filesystem::create_directories(dir);
  const std::string stem = (dir / std::filesystem::path(png).stem()).string();
  const std::string script = stem + ".gp";
  std::ofstream gp(script);
  gp << "set terminal " << pngTerminal() << " size " << chart.width << "," << chart.height << "\n";
  gp << "set output " << quote(png) << "\n";
  gp << "set title " << quote(chart.title) << "\n";
  gp << "set xlabel " << quote(chart.xlabel) << "\nset ylabel " << quote(chart.ylabel) << "\n";
  gp << "set grid\nset key outside right top\n";
  if (chart.equal_axes) gp << "set size ratio -1\n";
  std::string plot = "plot ";
  for (std::size_t i = 0; i < chart.series.size(); ++i) {
    const Series& s = chart.series[i];
    const std::string data = stem + "." + std::to_string(i) + ".dat";
    std::ofstream d(data);
    for (const auto& [x, y] : s.points) d << x << " " << y << "\n";
    if (s.points.empty()) d << "NaN NaN\n";
    plot +=
        (i ? ", " : "") + quote(data) + " using 1:2 with " + s.style + " title " + quote(s.title);
  }
  gp << plot << "\n";
  gp.close();
  const std::string cmd = "gnuplot " + quote(script) + " 2>" + quote(stem + ".log");
  const int rc = std::system(cmd.c_str());
  if (rc != 0) {
    if (error) *error = "gnuplot failed (exit " + std::to_string(rc) + "), see " + stem + ".log";
    return false;
  }
  return true;
}

}  // namespace tether::session
