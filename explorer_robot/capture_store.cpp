#include "explorer_robot/capture_store.h"

#include <fcntl.h>
#include <sys/statvfs.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <opencv2/imgcodecs.hpp>
#include <sstream>
#include <stdexcept>

namespace tether::explorer_robot {

namespace fs = std::filesystem;

namespace {
constexpr int kColumns = 22;

std::vector<std::string> splitCsv(const std::string& line) {
  std::vector<std::string> out;
  std::stringstream ss(line);
  std::string cell;
  while (std::getline(ss, cell, ',')) out.push_back(cell);
  if (!line.empty() && line.back() == ',') out.emplace_back();
  return out;
}

double toDouble(const std::string& s, const char* column) {
  try {
    std::size_t n = 0;
    const double v = std::stod(s, &n);
    if (n != s.size()) throw std::invalid_argument("");
    return v;
  } catch (const std::exception&) {
    throw std::invalid_argument(std::string("column ") + column + ": '" + s + "' is not a number");
  }
}

bool isFull(int err) { return err == ENOSPC || err == EDQUOT || err == EFBIG; }

// Throws StorageFull or std::runtime_error for errno `err` while writing `path`.
[[noreturn]] void throwWriteError(int err, const std::string& path) {
  const std::string what = "cannot write " + path + ": " + std::strerror(err);
  if (isFull(err)) throw StorageFull(what);
  throw std::runtime_error(what);
}

void writeAll(int fd, const char* data, std::size_t size, const std::string& path) {
  std::size_t off = 0;
  while (off < size) {
    const ssize_t n = ::write(fd, data + off, size - off);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) throwWriteError(errno, path);
    off += static_cast<std::size_t>(n);
  }
}

// Appends `text` and syncs it; on failure the file is cut back to what it held before, so that
// a full disk never leaves a torn line.
void appendDurably(const std::string& path, const std::string& text) {
  const int fd = ::open(path.c_str(), O_WRONLY | O_APPEND | O_CREAT, 0644);
  if (fd < 0) throw std::runtime_error("cannot open " + path + " for appending");
  const off_t before = ::lseek(fd, 0, SEEK_END);
  try {
    writeAll(fd, text.data(), text.size(), path);
    if (::fsync(fd) != 0) throwWriteError(errno, path);
  } catch (...) {
    if (before >= 0 && ::ftruncate(fd, before) == 0) ::fsync(fd);
    ::close(fd);
    throw;
  }
  ::close(fd);
}

// Writes `bytes` to `path` (created) and syncs it; removes it on failure.
void writeFileDurably(const std::string& path, const std::vector<uchar>& bytes) {
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  if (fd < 0) throwWriteError(errno, path);
  try {
    writeAll(fd, reinterpret_cast<const char*>(bytes.data()), bytes.size(), path);
  } catch (...) {
    ::close(fd);
    ::unlink(path.c_str());
    throw;
  }
  int err = ::fsync(fd) != 0 ? errno : 0;
  if (::close(fd) != 0 && err == 0) err = errno;
  if (err != 0) {
    ::unlink(path.c_str());
    throwWriteError(err, path);
  }
}

// Free bytes for an unprivileged writer on the filesystem of `dir` (max when unknown).
uint64_t freeBytes(const std::string& dir) {
  struct statvfs st {};
  if (::statvfs(dir.c_str(), &st) != 0) return UINT64_MAX;
  return static_cast<uint64_t>(st.f_bavail) * st.f_frsize;
}
}  // namespace

std::string CaptureStore::header() {
  return "capture_id,utime,leg,waypoint_id,heading_id,file,x,y,theta,"
         "cov_xx,cov_xy,cov_xt,cov_yy,cov_yt,cov_tt,odom_x,odom_y,odom_theta,"
         "tracker_valid,tracker_x,tracker_y,tracker_theta";
}

std::string CaptureStore::formatLine(const CaptureRecord& r) {
  std::ostringstream os;
  os << std::setprecision(10);
  const Eigen::Matrix3d& c = r.fused_cov;
  os << r.capture_id << ',' << r.utime << ',' << r.leg << ',' << r.waypoint_id << ','
     << r.heading_id << ',' << r.file << ',' << r.fused.x << ',' << r.fused.y << ','
     << r.fused.theta << ',' << c(0, 0) << ',' << c(0, 1) << ',' << c(0, 2) << ',' << c(1, 1) << ','
     << c(1, 2) << ',' << c(2, 2) << ',' << r.odometry.x << ',' << r.odometry.y << ','
     << r.odometry.theta << ',' << (r.tracker_valid ? 1 : 0) << ',' << r.tracker.x << ','
     << r.tracker.y << ',' << r.tracker.theta;
  return os.str();
}

CaptureRecord CaptureStore::parseLine(const std::string& line) {
  const auto f = splitCsv(line);
  if (static_cast<int>(f.size()) != kColumns) {
    throw std::invalid_argument("expected " + std::to_string(kColumns) + " columns, got " +
                                std::to_string(f.size()));
  }
  CaptureRecord r;
  r.capture_id = static_cast<int64_t>(toDouble(f[0], "capture_id"));
  r.utime = std::stoll(f[1]);
  r.leg = static_cast<int>(toDouble(f[2], "leg"));
  r.waypoint_id = static_cast<int>(toDouble(f[3], "waypoint_id"));
  r.heading_id = static_cast<int>(toDouble(f[4], "heading_id"));
  r.file = f[5];
  if (r.file.empty()) throw std::invalid_argument("column file is empty");
  r.fused = {toDouble(f[6], "x"), toDouble(f[7], "y"), toDouble(f[8], "theta")};
  const double xx = toDouble(f[9], "cov_xx"), xy = toDouble(f[10], "cov_xy"),
               xt = toDouble(f[11], "cov_xt"), yy = toDouble(f[12], "cov_yy"),
               yt = toDouble(f[13], "cov_yt"), tt = toDouble(f[14], "cov_tt");
  r.fused_cov << xx, xy, xt, xy, yy, yt, xt, yt, tt;
  r.odometry = {toDouble(f[15], "odom_x"), toDouble(f[16], "odom_y"),
                toDouble(f[17], "odom_theta")};
  r.tracker_valid = toDouble(f[18], "tracker_valid") != 0.0;
  r.tracker = {toDouble(f[19], "tracker_x"), toDouble(f[20], "tracker_y"),
               toDouble(f[21], "tracker_theta")};
  return r;
}

CaptureStore::CaptureStore(const std::string& session_dir, uint64_t reserve_bytes)
    : reserve_bytes_(reserve_bytes) {
  captures_dir_ = (fs::path(session_dir) / "captures").string();
  index_path_ = (fs::path(captures_dir_) / "index.csv").string();
  std::error_code ec;
  fs::create_directories(captures_dir_, ec);
  if (ec) throw std::runtime_error("cannot create " + captures_dir_ + ": " + ec.message());

  std::ifstream in(index_path_);
  if (!in) {
    appendDurably(index_path_, header() + "\n");
    return;
  }
  std::string line;
  int line_no = 0;
  bool complete_last_line = true;
  while (std::getline(in, line)) {
    ++line_no;
    complete_last_line = !in.eof();
    if (line_no == 1) {
      if (line != header())
        throw std::runtime_error(index_path_ + ":1: not a capture index header");
      continue;
    }
    if (line.empty()) continue;
    CaptureRecord r;
    try {
      r = parseLine(line);
    } catch (const std::invalid_argument& e) {
      // A torn last line (the process died while appending) is dropped; that capture is retaken.
      if (!complete_last_line) break;
      throw std::runtime_error(index_path_ + ":" + std::to_string(line_no) + ": " + e.what());
    }
    if (!fs::exists(fs::path(captures_dir_) / r.file)) {
      throw std::runtime_error(index_path_ + ":" + std::to_string(line_no) + ": image file '" +
                               r.file + "' is missing");
    }
    done_.insert({r.waypoint_id, r.heading_id});
    next_id_ = std::max(next_id_, r.capture_id + 1);
    records_.push_back(r);
  }
  if (!complete_last_line && line_no > 1) {
    // Rewrite the index without the torn line so that appends start on a fresh line.
    std::string text = header() + "\n";
    for (const auto& r : records_) text += formatLine(r) + "\n";
    const std::string tmp = index_path_ + ".tmp";
    { std::ofstream(tmp, std::ios::trunc) << text; }
    fs::rename(tmp, index_path_);
  }
}

CaptureRecord CaptureStore::append(CaptureRecord record, const cv::Mat& image) {
  record.capture_id = next_id_;
  std::ostringstream name;
  name << std::setw(6) << std::setfill('0') << record.capture_id << "_w" << record.waypoint_id
       << "_h" << record.heading_id << ".png";
  record.file = name.str();
  const std::string final_path = (fs::path(captures_dir_) / record.file).string();
  const std::string tmp_path = final_path + ".tmp.png";
  std::vector<uchar> png;
  if (!cv::imencode(".png", image, png)) throw std::runtime_error("cannot encode " + final_path);
  const uint64_t free = freeBytes(captures_dir_);
  if (free < png.size() + reserve_bytes_) {
    throw StorageFull("no room for " + final_path + ": " + std::to_string(free / 1000000) +
                      " MB free, a capture needs " + std::to_string(png.size() / 1000) +
                      " kB and " + std::to_string(reserve_bytes_ / 1000000) +
                      " MB are kept in reserve");
  }
  writeFileDurably(tmp_path, png);
  fs::rename(tmp_path, final_path);
  try {
    appendDurably(index_path_, formatLine(record) + "\n");
  } catch (...) {
    fs::remove(final_path);  // an image without its index line would be taken again anyway
    throw;
  }
  done_.insert({record.waypoint_id, record.heading_id});
  records_.push_back(record);
  ++next_id_;
  return record;
}

}  // namespace tether::explorer_robot
