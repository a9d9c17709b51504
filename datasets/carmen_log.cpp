#include "datasets/carmen_log.h"

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <memory>
#include <sstream>
#include <stdexcept>

#include "common/angle.h"
#include "common/shell_quote.h"

namespace tether::datasets {

namespace {

[[noreturn]] void fail(const std::string& source, int line_no, const std::string& what) {
  throw std::runtime_error(source + ":" + std::to_string(line_no) + ": FLASER " + what);
}

double number(const std::vector<std::string>& tok, size_t i, const std::string& field,
              const std::string& source, int line_no) {
  if (i >= tok.size()) fail(source, line_no, "line ends before " + field);
  const char* s = tok[i].c_str();
  char* end = nullptr;
  errno = 0;
  const double v = std::strtod(s, &end);
  if (end == s || *end != '\0' || errno == ERANGE || !std::isfinite(v)) {
    fail(source, line_no, field + " '" + tok[i] + "' is not a number");
  }
  return v;
}

bool endsWith(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() &&
         s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

}  // namespace

CarmenScan parseFlaserLine(const std::string& line, const std::string& source, int line_no) {
  std::istringstream in(line);
  std::vector<std::string> tok;
  std::string t;
  while (in >> t) tok.push_back(t);
  if (tok.empty() || tok[0] != "FLASER") fail(source, line_no, "line expected");
  const double n_d = number(tok, 1, "beam count", source, line_no);
  if (n_d < 1 || n_d > 100000 || n_d != std::floor(n_d)) {
    fail(source, line_no, "beam count '" + tok[1] + "' (expected 1..100000)");
  }
  const int n = static_cast<int>(n_d);
  CarmenScan s;
  s.line = line_no;
  s.ranges.resize(n);
  for (int i = 0; i < n; ++i) {
    const double r = number(tok, 2 + i, "range " + std::to_string(i), source, line_no);
    if (r < 0) fail(source, line_no, "range " + std::to_string(i) + " is negative: " + tok[2 + i]);
    s.ranges[i] = static_cast<float>(r);
  }
  size_t k = 2 + n;
  const double x = number(tok, k, "x", source, line_no);
  const double y = number(tok, k + 1, "y", source, line_no);
  const double th = number(tok, k + 2, "theta", source, line_no);
  const double ox = number(tok, k + 3, "odom_x", source, line_no);
  const double oy = number(tok, k + 4, "odom_y", source, line_no);
  const double oth = number(tok, k + 5, "odom_theta", source, line_no);
  s.timestamp = number(tok, k + 6, "timestamp", source, line_no);
  s.laser_pose = common::Pose2(x, y, th);
  s.odom_pose = common::Pose2(ox, oy, oth);
  s.angle_min = -0.5 * common::kPi;
  s.angle_increment = (n % 2 == 1 && n > 1) ? common::kPi / (n - 1) : common::kPi / n;
  return s;
}

CarmenLog readCarmenLog(const std::string& path) {
  CarmenLog log;
  log.path = path;
  std::unique_ptr<FILE, int (*)(FILE*)> pipe(nullptr, pclose);
  std::ifstream file;
  const bool gz = endsWith(path, ".gz");
  if (gz) {
    if (!std::ifstream(path)) throw std::runtime_error(path + ": cannot open CARMEN log");
    pipe.reset(popen(("gzip -dc " + common::shellQuote(path) + " 2>/dev/null").c_str(), "r"));
    if (!pipe) throw std::runtime_error(path + ": cannot start gzip -dc");
  } else {
    file.open(path);
    if (!file) throw std::runtime_error(path + ": cannot open CARMEN log");
  }
  std::string line;
  auto next = [&]() -> bool {
    if (!gz) return static_cast<bool>(std::getline(file, line));
    line.clear();
    char buf[65536];
    while (std::fgets(buf, sizeof buf, pipe.get())) {
      line += buf;
      if (!line.empty() && line.back() == '\n') {
        line.pop_back();
        return true;
      }
    }
    return !line.empty();
  };
  while (next()) {
    ++log.lines;
    if (line.rfind("FLASER ", 0) == 0) {
      log.scans.push_back(parseFlaserLine(line, path, log.lines));
    } else {
      ++log.other_lines;
    }
  }
  if (gz) {
    const int status = pclose(pipe.release());
    if (status != 0) {
      throw std::runtime_error(path + ": gzip -dc failed (exit status " + std::to_string(status) +
                               "): not a gzip file or truncated");
    }
  }
  return log;
}

}  // namespace tether::datasets
