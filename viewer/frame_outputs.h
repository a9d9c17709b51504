#pragma once
// Where frames go: a video file (cv::VideoWriter), numbered PNG files, a window.

#include <cstdint>
#include <opencv2/core.hpp>
#include <opencv2/videoio.hpp>
#include <string>

namespace tether::viewer {

// The fourcc used for a video file name: "mp4v" for .mp4 / .m4v / .mov (Debian's OpenCV 4.6
// with FFmpeg writes it), "MJPG" for .avi, "mp4v" otherwise.
std::string fourccForFile(const std::string& path);

// Writes frames to a video at `fps` frames per second (message time, so that a video without
// skipped frames plays at the session's speed). Opens on the first frame, whose size all later
// frames must have (others are resized).
class VideoRecorder {
 public:
  // fourcc: 4 characters, or empty for fourccForFile(path).
  VideoRecorder(std::string path, double fps, std::string fourcc = "");
  ~VideoRecorder();
  VideoRecorder(const VideoRecorder&) = delete;
  VideoRecorder& operator=(const VideoRecorder&) = delete;

  // Throws std::runtime_error naming the file and codec when the writer cannot open.
  void write(const cv::Mat& frame);
  void close();
  int64_t frames() const { return frames_; }
  const std::string& path() const { return path_; }

 private:
  std::string path_;
  double fps_;
  std::string fourcc_;
  cv::VideoWriter writer_;
  cv::Size size_;
  int64_t frames_ = 0;
};

// Writes DIR/frame_000000.png, frame_000001.png, ... (numbered in writing order).
class PngSequence {
 public:
  // Creates the directory; throws std::runtime_error naming it when that fails.
  explicit PngSequence(std::string dir);
  // Throws std::runtime_error naming the file when it cannot be written.
  void write(const cv::Mat& frame);
  static std::string fileName(int64_t index);  // "frame_000042.png"
  int64_t frames() const { return frames_; }

 private:
  std::string dir_;
  int64_t frames_ = 0;
};

// A HighGUI window. show() returns false once the user closed it (q, Esc or the close box).
class Window {
 public:
  explicit Window(std::string title);
  ~Window();
  bool show(const cv::Mat& frame);
  // Keeps the window responsive between frames; false once closed.
  bool poll();

 private:
  std::string title_;
  bool open_ = false;
};

}  // namespace tether::viewer
