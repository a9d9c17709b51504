#include "session/walk_stops.h"

#include <fstream>
#include <map>
#include <stdexcept>

namespace tether::session {

namespace {

// Cells between commas; "a,,b," has four (empty ones kept: a stop without a fix has them).
std::vector<std::string> splitCsv(const std::string& line) {
  std::vector<std::string> cells;
  for (std::size_t from = 0;;) {
    const std::size_t comma = line.find(',', from);
    cells.push_back(
        line.substr(from, comma == std::string::npos ? std::string::npos : comma - from));
    if (comma == std::string::npos) return cells;
    from = comma + 1;
  }
}

}  // namespace

std::vector<WalkStopRow> readWalkStops(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot open the walk's stops " + path);
  std::string line;
  if (!std::getline(in, line)) throw std::runtime_error(path + ": empty (no header line)");
  std::map<std::string, std::size_t> column;
  const std::vector<std::string> header = splitCsv(line);
  for (std::size_t i = 0; i < header.size(); ++i) column[header[i]] = i;
  for (const char* need : {"step", "utime", "image_utime", "reached", "x", "y", "theta", "odom_x",
                           "odom_y", "odom_theta", "fix_x", "fix_y", "fix_theta", "outcome"}) {
    if (!column.count(need))
      throw std::runtime_error(path + ": the header has no column '" + need + "'");
  }

  std::vector<WalkStopRow> rows;
  int line_no = 1;
  while (std::getline(in, line)) {
    ++line_no;
    if (line.empty()) continue;
    const std::vector<std::string> cells = splitCsv(line);
    if (cells.size() != header.size()) {
      throw std::runtime_error(path + " line " + std::to_string(line_no) + ": " +
                               std::to_string(cells.size()) + " cells, the header has " +
                               std::to_string(header.size()));
    }
    auto cell = [&](const char* name) -> const std::string& { return cells[column.at(name)]; };
    auto number = [&](const char* name) {
      try {
        std::size_t used = 0;
        const double v = std::stod(cell(name), &used);
        if (used == cell(name).size()) return v;
      } catch (const std::exception&) {
      }
      throw std::runtime_error(path + " line " + std::to_string(line_no) + ": column '" + name +
                               "' is '" + cell(name) + "', expected a number");
    };
    WalkStopRow r;
    r.step = static_cast<int>(number("step"));
    r.utime = static_cast<int64_t>(number("utime"));
    r.image_utime = static_cast<int64_t>(number("image_utime"));
    r.reached = number("reached") != 0.0;
    r.fused = common::Pose2(number("x"), number("y"), number("theta"));
    r.odometry = common::Pose2(number("odom_x"), number("odom_y"), number("odom_theta"));
    if (!cell("fix_x").empty())
      r.fix = common::Pose2(number("fix_x"), number("fix_y"), number("fix_theta"));
    r.outcome = cell("outcome");
    if (column.count("views")) r.views = static_cast<int>(number("views"));
    rows.push_back(r);
  }
  return rows;
}

}  // namespace tether::session
