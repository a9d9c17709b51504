#include "viewer/frame_outputs.h"

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <filesystem>
#include <opencv2/highgui.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <stdexcept>

namespace tether::viewer {

std::string fourccForFile(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return std::tolower(c); });
  if (ext == ".avi") return "MJPG";
  return "mp4v";
}

VideoRecorder::VideoRecorder(std::string path, double fps, std::string fourcc)
    : path_(std::move(path)),
      fps_(fps),
      fourcc_(fourcc.empty() ? fourccForFile(path_) : std::move(fourcc)) {
  if (fourcc_.size() != 4) {
    throw std::invalid_argument("video codec '" + fourcc_ + "': expected a 4-character fourcc");
  }
  if (!(fps_ > 0.0)) throw std::invalid_argument("video frame rate: expected > 0");
}

VideoRecorder::~VideoRecorder() { close(); }

void VideoRecorder::write(const cv::Mat& frame) {
  if (!writer_.isOpened()) {
    size_ = frame.size();
    const int code = cv::VideoWriter::fourcc(fourcc_[0], fourcc_[1], fourcc_[2], fourcc_[3]);
    if (!writer_.open(path_, code, fps_, size_, true)) {
      throw std::runtime_error("cannot open video '" + path_ + "' with codec " + fourcc_ +
                               " (try a .avi name or --fourcc)");
    }
  }
  if (frame.size() != size_) {
    cv::Mat resized;
    cv::resize(frame, resized, size_);
    writer_.write(resized);
  } else {
    writer_.write(frame);
  }
  ++frames_;
}

void VideoRecorder::close() {
  if (writer_.isOpened()) writer_.release();
}

PngSequence::PngSequence(std::string dir) : dir_(std::move(dir)) {
  std::error_code ec;
  std::filesystem::create_directories(dir_, ec);
  if (ec || !std::filesystem::is_directory(dir_)) {
    throw std::runtime_error("cannot create PNG directory '" + dir_ + "': " + ec.message());
  }
}

std::string PngSequence::fileName(int64_t index) {
  char name[40];
  std::snprintf(name, sizeof name, "frame_%06lld.png", static_cast<long long>(index));
  return name;
}

void PngSequence::write(const cv::Mat& frame) {
  const std::string file = (std::filesystem::path(dir_) / fileName(frames_)).string();
  // Fast compression: the viewer must keep up with the session.
  if (!cv::imwrite(file, frame, {cv::IMWRITE_PNG_COMPRESSION, 1}))
    throw std::runtime_error("cannot write '" + file + "'");
  ++frames_;
}

Window::Window(std::string title) : title_(std::move(title)) {
  cv::namedWindow(title_, cv::WINDOW_AUTOSIZE);
  open_ = true;
}

Window::~Window() {
  if (open_) cv::destroyWindow(title_);
}

bool Window::show(const cv::Mat& frame) {
  if (!open_) return false;
  cv::imshow(title_, frame);
  return poll();
}

bool Window::poll() {
  if (!open_) return false;
  const int key = cv::waitKey(1);
  if (key == 'q' || key == 27 || cv::getWindowProperty(title_, cv::WND_PROP_VISIBLE) < 1.0) {
    cv::destroyWindow(title_);
    open_ = false;
  }
  return open_;
}

}  // namespace tether::viewer
