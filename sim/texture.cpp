#include "sim/texture.h"

#include <cmath>
#include <cstdlib>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

namespace tether::sim {

Texture::Texture(const cv::Mat& gray) {
  CV_Assert(gray.type() == CV_8UC1 && !gray.empty());
  levels_.push_back(gray.clone());
  while (levels_.back().cols > 16 && levels_.back().rows > 16) {
    cv::Mat next;
    cv::pyrDown(levels_.back(), next);
    levels_.push_back(next);
  }
}

int Texture::levelFor(double texels_per_pixel) const {
  if (!(texels_per_pixel > 1.0)) return 0;
  const int l = static_cast<int>(std::log2(texels_per_pixel));
  return l < levelCount() ? l : levelCount() - 1;
}

float Texture::sample(double u, double v, int level) const {
  const cv::Mat& m = levels_[level];
  const double s = std::ldexp(1.0, -level);
  // Level-l texel centres sit at integer coordinates of that level.
  const double x = u * s - 0.5, y = v * s - 0.5;
  const double fx = std::floor(x), fy = std::floor(y);
  const float ax = static_cast<float>(x - fx), ay = static_cast<float>(y - fy);
  const int w = m.cols, h = m.rows;
  int x0 = static_cast<int>(fx) % w, y0 = static_cast<int>(fy) % h;
  if (x0 < 0) x0 += w;
  if (y0 < 0) y0 += h;
  const int x1 = x0 + 1 == w ? 0 : x0 + 1, y1 = y0 + 1 == h ? 0 : y0 + 1;
  const uint8_t* r0 = m.ptr<uint8_t>(y0);
  const uint8_t* r1 = m.ptr<uint8_t>(y1);
  const float top = r0[x0] + ax * (r0[x1] - r0[x0]);
  const float bot = r1[x0] + ax * (r1[x1] - r1[x0]);
  return (top + ay * (bot - top)) * (1.0f / 255.0f);
}

bool TextureLibrary::load(const std::string& name) {
  if (textures_.count(name)) return true;
  const cv::Mat img = cv::imread(dir_ + "/" + name, cv::IMREAD_GRAYSCALE);
  if (img.empty()) return false;
  textures_[name] = std::make_shared<const Texture>(img);
  return true;
}

const Texture* TextureLibrary::find(const std::string& name) const {
  auto it = textures_.find(name);
  return it == textures_.end() ? nullptr : it->second.get();
}

std::string defaultTextureDir() {
  if (const char* env = std::getenv("TETHER_TEXTURE_DIR"); env && *env) return env;
#ifdef TETHER_TEXTURE_DIR_DEFAULT
  return TETHER_TEXTURE_DIR_DEFAULT;
#else
  return "";
#endif
}

}  // namespace tether::sim
