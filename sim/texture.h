#pragma once
// Grey-level textures (photographs) with a mip pyramid, sampled bilinearly with wrap-around.
// Intensities are in [0, 1].

#include <map>
#include <memory>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

namespace tether::sim {

class Texture {
 public:
  // gray: CV_8UC1. Builds levels down to about 8 px.
  explicit Texture(const cv::Mat& gray);
  int width() const { return levels_[0].cols; }
  int height() const { return levels_[0].rows; }
  int levelCount() const { return static_cast<int>(levels_.size()); }
  // (u, v) in level-0 pixel units (u right, v down); any value, the texture repeats.
  float sample(double u, double v, int level = 0) const;
  // The level whose texel size best matches `texels_per_pixel` level-0 texels per image pixel.
  int levelFor(double texels_per_pixel) const;

 private:
  std::vector<cv::Mat> levels_;
};

// Textures by file name, loaded from one directory.
class TextureLibrary {
 public:
  explicit TextureLibrary(std::string dir) : dir_(std::move(dir)) {}
  // Loads `name` (a file in dir) unless loaded; returns false if it cannot be read.
  bool load(const std::string& name);
  // nullptr when not loaded.
  const Texture* find(const std::string& name) const;
  const std::string& dir() const { return dir_; }

 private:
  std::string dir_;
  std::map<std::string, std::shared_ptr<const Texture>> textures_;
};

// The directory of the world textures: $TETHER_TEXTURE_DIR if set, else the directory of
// opencv-doc's sample images found at configure time (compile definition), else "".
std::string defaultTextureDir();

}  // namespace tether::sim
