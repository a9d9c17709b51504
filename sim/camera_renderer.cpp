#include "sim/camera_renderer.h"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>

#include "common/angle.h"
#include "common/target_geometry.h"
#include "sim/geometry2d.h"
#include "sim/scene_variants.h"

namespace tether::sim {

using common::kPi;
using common::Pose2;

namespace {

enum class Kind : uint8_t { kWall, kBoxFace, kFin, kBody, kHelix };

// One vertical surface: a segment (walls, box faces, fins) or a cylinder (bodies, helix).
struct Surface {
  Kind kind;
  Eigen::Vector2d a = Eigen::Vector2d::Zero(), b = Eigen::Vector2d::Zero();  // or centre in a
  double radius = 0;                                                         // cylinders
  double bottom = 0, top = 0;
  const Texture* tex = nullptr;
  double tex_h_m = 1, tex_w_m = 1;  // metres per texture copy
  double intensity = 0.5;
  double shade = 1.0;                                 // lighting of a flat face
  Eigen::Vector2d outward = Eigen::Vector2d::Zero();  // box faces: outward normal
  const Wall* wall = nullptr;
  double heading = 0;   // cylinders: body heading (helix azimuth origin)
  bool opaque = false;  // hides everything behind it, floor to ceiling
};

struct Hit {
  float t;  // depth along the optical axis (m)
  float s;  // metres along a segment from a; azimuth (rad, body frame) on a cylinder
  int surface;
};

// Deterministic hash of a floor tile, for per-tile brightness variation.
inline double tileHash(long x, long y) {
  uint64_t h = static_cast<uint64_t>(x) * 0x9E3779B97F4A7C15ull ^
               static_cast<uint64_t>(y) * 0xC2B2AE3D27D4EB4Full;
  h ^= h >> 29;
  h *= 0xBF58476D1CE4E5B9ull;
  h ^= h >> 32;
  return static_cast<double>(h & 0xFFFF) / 65535.0;
}

double faceShade(const Eigen::Vector2d& dir, double light_azimuth) {
  const Eigen::Vector2d n(-dir.y(), dir.x());
  const Eigen::Vector2d l(std::cos(light_azimuth), std::sin(light_azimuth));
  return 0.72 + 0.28 * std::abs(n.normalized().dot(l));
}

void textureSize(const Texture* tex, double scale, double* h_m, double* w_m) {
  *h_m = scale;
  *w_m = tex ? scale * tex->width() / static_cast<double>(tex->height()) : scale;
}

std::vector<Surface> collectSurfaces(const World& world, const std::vector<RobotBody>& robots) {
  std::vector<Surface> out;
  const double ceiling = world.appearance.ceiling_height;
  const double la = world.appearance.light_azimuth;
  const TextureLibrary* lib = world.textures.get();
  for (const auto& w : world.walls) {
    Surface s;
    s.kind = Kind::kWall;
    s.a = w.a;
    s.b = w.b;
    s.top = w.height;
    s.tex = (lib && !w.texture.empty()) ? lib->find(w.texture) : nullptr;
    textureSize(s.tex, w.texture_scale, &s.tex_h_m, &s.tex_w_m);
    s.intensity = w.intensity;
    s.shade = faceShade(w.b - w.a, la);
    s.wall = &w;
    s.opaque = w.height >= ceiling - 1e-9;
    out.push_back(s);
  }
  for (const auto& b : world.boxes) {
    const auto c = b.corners();
    const Texture* tex = (lib && !b.texture.empty()) ? lib->find(b.texture) : nullptr;
    for (int i = 0; i < 4; ++i) {
      Surface s;
      s.kind = Kind::kBoxFace;
      s.a = c[i];
      s.b = c[(i + 1) % 4];
      s.top = b.height;
      s.tex = tex;
      textureSize(tex, b.texture_scale, &s.tex_h_m, &s.tex_w_m);
      s.intensity = b.intensity;
      s.shade = faceShade(s.b - s.a, la);
      const Eigen::Vector2d e = s.b - s.a;
      s.outward = Eigen::Vector2d(e.y(), -e.x()).normalized();
      s.opaque = b.height >= ceiling - 1e-9;
      out.push_back(s);
    }
  }
  const common::HelixTarget helix;
  const common::ThreePlaneTarget fins;
  for (const auto& r : robots) {
    Surface body;
    body.kind = Kind::kBody;
    body.a = r.pose.translation();
    body.radius = r.radius;
    body.top = r.height;
    body.intensity = r.intensity;
    body.heading = r.pose.theta;
    body.tex = r.texture;
    textureSize(r.texture, r.texture_scale, &body.tex_h_m, &body.tex_w_m);
    out.push_back(body);
    if (r.helix_target) {
      Surface h;
      h.kind = Kind::kHelix;
      h.a = r.pose.translation();
      h.radius = helix.radius;
      h.bottom = std::min(r.height, helix.patternBottom() - 0.02);
      h.top = helix.top;
      h.heading = r.pose.theta;
      out.push_back(h);
    }
    if (r.three_plane_target) {
      for (int i = 0; i < 3; ++i) {
        Surface f;
        f.kind = Kind::kFin;
        f.a = r.pose.translation();
        f.b = fins.finTip(r.pose, i);
        f.bottom = fins.bottom;
        f.top = fins.bottom + fins.height;
        f.intensity = 0.8;
        f.shade = faceShade(f.b - f.a, la);
        out.push_back(f);
      }
    }
  }
  return out;
}

// Camera frame coordinates (forward, left) of a world point on the floor plan.
struct PlanFrame {
  Eigen::Vector2d o, f, l;
  Eigen::Vector2d toCam(const Eigen::Vector2d& p) const {
    const Eigen::Vector2d d = p - o;
    return {d.dot(f), d.dot(l)};
  }
};

// The scene's light at a point of the floor plan relative to the mapped scene's: the overall
// intensity times the dimming of every lamp switched off near it.
struct Lighting {
  explicit Lighting(const Appearance& app)
      : active(app.light_intensity != 1.0 || !app.lamps_off.empty()),
        intensity(app.light_intensity),
        off(app.lamps_off) {}
  double at(double x, double y) const {
    double m = intensity;
    for (const LampOff& l : off) {
      const double d2 = (x - l.at.x()) * (x - l.at.x()) + (y - l.at.y()) * (y - l.at.y());
      const double r2 = l.radius * l.radius;
      if (d2 < r2) m *= 1.0 - l.depth * (1.0 - d2 / r2) * (1.0 - d2 / r2);
    }
    return m;
  }
  // The ceiling panel of cell (gx, gy) (1.2 m x 2.4 m cells) is one of those switched off.
  bool panelOff(double cell_x, double cell_y) const {
    for (const LampOff& l : off) {
      if (std::hypot((cell_x + 0.5) * 1.2 - l.at.x(), (cell_y + 0.5) * 2.4 - l.at.y()) < 0.6)
        return true;
    }
    return false;
  }
  bool active;
  double intensity;
  const std::vector<LampOff>& off;
};

}  // namespace

std::optional<Eigen::Vector2d> projectPoint(const Pose2& camera, const CameraModel& model,
                                            const Eigen::Vector3d& p) {
  const auto k = model.intrinsics();
  const double dx = p.x() - camera.x, dy = p.y() - camera.y;
  const double fwd = std::cos(camera.theta) * dx + std::sin(camera.theta) * dy;
  const double left = -std::sin(camera.theta) * dx + std::cos(camera.theta) * dy;
  const double up = p.z() - model.height_m;
  const double ct = std::cos(model.tilt), st = std::sin(model.tilt);
  const double zc = ct * fwd + st * up;
  const double yc = -(ct * up - st * fwd);
  const double xc = -left;
  if (zc <= 1e-9) return std::nullopt;
  return Eigen::Vector2d(k.cx + k.fx * xc / zc, k.cy + k.fy * yc / zc);
}

namespace {

// The scene rasterised column by column for one level view (see camera_renderer.h).
class LevelRasterizer {
 public:
  LevelRasterizer(const World& world, const LevelView& view, const std::vector<RobotBody>& robots)
      : world_(world),
        app_(world.appearance),
        k_(view.k),
        w_(view.width),
        h_px_(view.height),
        h_(view.position.z()),
        surfaces_(collectSurfaces(world, robots)),
        lighting_(world.appearance),
        floor_tex_((world.textures && !app_.floor_texture.empty())
                       ? world.textures->find(app_.floor_texture)
                       : nullptr),
        light_c_(std::cos(app_.light_azimuth)),
        light_s_(std::sin(app_.light_azimuth)) {
    pf_.o = view.position.head<2>();
    pf_.f = Eigen::Vector2d(std::cos(view.yaw), std::sin(view.yaw));
    pf_.l = Eigen::Vector2d(-pf_.f.y(), pf_.f.x());
    right_ = -pf_.l;
    // Column i's ray: o + t * (f + x_i * right), t = depth along the optical axis.
    xr_.resize(w_);
    for (int i = 0; i < w_; ++i) xr_[i] = (i - k_.cx) / k_.fx;
    // Floor and ceiling depth and distance shading depend on the row only.
    const double ceiling = app_.ceiling_height;
    row_t_.assign(h_px_, 0.0);
    row_shade_.assign(h_px_, 0.0);
    for (int j = 0; j < h_px_; ++j) {
      const double dv = j - k_.cy;
      if (dv > 1e-9) {
        row_t_[j] = k_.fy * h_ / dv;
        row_shade_[j] = 0.7 + 0.3 * std::exp(-row_t_[j] / 5.0);
      } else if (dv < -1e-9) {
        row_t_[j] = k_.fy * (ceiling - h_) / -dv;
        row_shade_[j] = 0.75 + 0.25 * std::exp(-row_t_[j] / 6.0);
      }
    }
  }

  cv::Mat render() {
    castSurfaces();
    // Column-major radiance buffer: column i occupies buf[i*H .. i*H+H).
    cv::Mat buf(w_, h_px_, CV_32F);
    for (int i = 0; i < w_; ++i) {
      float* col = buf.ptr<float>(i);
      const Eigen::Vector2d d = pf_.f + xr_[i] * right_;
      shadeBackground(d, col);
      shadeHits(cols_[i], d, col);
    }
    cv::Mat img;
    cv::transpose(buf, img);
    return img;
  }

 private:
  static constexpr double kNear = 1e-3;

  // Every surface's hits, per column it spans.
  void castSurfaces() {
    cols_.assign(w_, {});
    for (auto& c : cols_) c.reserve(8);
    for (int si = 0; si < static_cast<int>(surfaces_.size()); ++si) {
      const Surface& s = surfaces_[si];
      if (s.kind == Kind::kBody || s.kind == Kind::kHelix) {
        castCylinder(s, si);
      } else {
        castSegment(s, si);
      }
    }
  }

  void castCylinder(const Surface& s, int si) {
    const Eigen::Vector2d c = pf_.toCam(s.a);
    const double dist = c.norm();
    if (dist <= s.radius + kNear || c.x() + s.radius < kNear) return;
    const double g = std::atan2(c.y(), c.x()), dlt = std::asin(s.radius / dist);
    const double lo = std::max(g - dlt, -0.5 * kPi + 1e-6),
                 hi = std::min(g + dlt, 0.5 * kPi - 1e-6);
    if (lo >= hi) return;
    // Column u = cx - fx * tan(angle); a larger angle (more to the left) is a smaller u.
    const int i0 = std::max(0, static_cast<int>(std::ceil(k_.cx - k_.fx * std::tan(hi))));
    const int i1 = std::min(w_ - 1, static_cast<int>(std::floor(k_.cx - k_.fx * std::tan(lo))));
    for (int i = i0; i <= i1; ++i) {
      // |(t, -t x_i) - c|^2 = r^2 in the (forward, left) frame.
      const Eigen::Vector2d d(1.0, -xr_[i]);
      const double A = d.squaredNorm(), B = -2.0 * d.dot(c),
                   C = c.squaredNorm() - s.radius * s.radius;
      const double disc = B * B - 4 * A * C;
      if (disc < 0) continue;
      const double t = (-B - std::sqrt(disc)) / (2 * A);
      if (t < kNear) continue;
      const Eigen::Vector2d pw = pf_.o + t * (pf_.f + xr_[i] * right_);
      const double az = std::atan2(pw.y() - s.a.y(), pw.x() - s.a.x()) - s.heading;
      cols_[i].push_back({static_cast<float>(t), static_cast<float>(az), si});
    }
  }

  void castSegment(const Surface& s, int si) {
    Eigen::Vector2d a = pf_.toCam(s.a), b = pf_.toCam(s.b);
    if (a.x() < kNear && b.x() < kNear) return;
    // Clip to the near plane for the column range only; hits use the exact segment.
    if (a.x() < kNear) a = a + (b - a) * ((kNear - a.x()) / (b.x() - a.x()));
    if (b.x() < kNear) b = b + (a - b) * ((kNear - b.x()) / (a.x() - b.x()));
    const double ua = k_.cx - k_.fx * a.y() / a.x(), ub = k_.cx - k_.fx * b.y() / b.x();
    const int i0 = std::max(0, static_cast<int>(std::ceil(std::min(ua, ub))));
    const int i1 = std::min(w_ - 1, static_cast<int>(std::floor(std::max(ua, ub))));
    const double len = (s.b - s.a).norm();
    for (int i = i0; i <= i1; ++i) {
      const Eigen::Vector2d d = pf_.f + xr_[i] * right_;
      double frac = 0;
      const auto t = raySegment(pf_.o, d, s.a, s.b, &frac);
      if (!t || *t < kNear) continue;
      cols_[i].push_back({static_cast<float>(*t), static_cast<float>(frac * len), si});
    }
  }

  // Floor and ceiling of the column along direction d.
  void shadeBackground(const Eigen::Vector2d& d, float* col) const {
    const double horizon = 0.5 * (app_.floor_intensity + app_.ceiling_intensity);
    for (int j = 0; j < h_px_; ++j) {
      const double t = row_t_[j];
      if (t == 0.0) {
        col[j] = static_cast<float>(horizon);
        continue;
      }
      const double px = pf_.o.x() + t * d.x(), py = pf_.o.y() + t * d.y();
      const double v = j > k_.cy ? floorAt(px, py, t) : ceilingAt(px, py);
      col[j] = static_cast<float>(v * row_shade_[j]);
    }
  }

  double floorAt(double px, double py, double t) const {
    double v = app_.floor_intensity;
    if (app_.floor_tile > 0) {
      const double gx = px / app_.floor_tile, gy = py / app_.floor_tile;
      const double fxl = std::floor(gx), fyl = std::floor(gy);
      v *= 0.9 + 0.2 * tileHash(static_cast<long>(fxl), static_cast<long>(fyl));
      // Grout lines, faded out where a pixel covers more than the line.
      const double foot = t / k_.fy / app_.floor_tile;  // tile fraction per pixel
      if (foot < 0.02) {
        const double ex = std::min(gx - fxl, 1 - (gx - fxl)),
                     ey = std::min(gy - fyl, 1 - (gy - fyl));
        if (std::min(ex, ey) < 0.012) v *= 0.55 + 0.45 * foot / 0.02;
      }
    }
    if (floor_tex_) {
      const double per_m = floor_tex_->height() / app_.floor_texture_scale;
      const int lvl = floor_tex_->levelFor(per_m * t / k_.fy * 1.5);
      v *= 0.5 + floor_tex_->sample(px * per_m, -py * per_m, lvl);
    }
    if (lighting_.active) v *= lighting_.at(px, py);
    return v;
  }

  double ceilingAt(double px, double py) const {
    double v = app_.ceiling_intensity;
    bool lamp = false;
    if (app_.ceiling_lights) {
      const double gx = px / 1.2 - std::floor(px / 1.2), gy = py / 2.4 - std::floor(py / 2.4);
      lamp = gx > 0.3 && gx < 0.7 && gy > 0.15 && gy < 0.85;
      if (lamp) v = 1.0;
    }
    if (lighting_.active) {
      // The lamps shine as before unless switched off; the ceiling is lit like the room.
      if (lamp && lighting_.panelOff(std::floor(px / 1.2), std::floor(py / 2.4))) lamp = false;
      if (!lamp) v = app_.ceiling_intensity * lighting_.at(px, py);
    }
    return v;
  }

  // The column's surfaces, nearest last (nearer surfaces overwrite farther ones), up to the
  // first opaque one.
  void shadeHits(std::vector<Hit>& hits, const Eigen::Vector2d& d, float* col) const {
    if (hits.empty()) return;
    std::sort(hits.begin(), hits.end(), [](const Hit& x, const Hit& y) { return x.t < y.t; });
    std::size_t n = hits.size();
    for (std::size_t k = 0; k < hits.size(); ++k) {
      if (surfaces_[hits[k].surface].opaque) {
        n = k + 1;
        break;
      }
    }
    for (std::size_t k = n; k-- > 0;) {
      const Hit& hit = hits[k];
      const Surface& s = surfaces_[hit.surface];
      const double t = hit.t;
      const double m_per_px = t / k_.fy;
      const int j0 = std::max(0, static_cast<int>(std::ceil(k_.cy + (h_ - s.top) / m_per_px)));
      const int j1 =
          std::min(h_px_ - 1, static_cast<int>(std::floor(k_.cy + (h_ - s.bottom) / m_per_px)));
      if (j0 > j1) continue;
      double light = 0.8 + 0.2 * std::exp(-t / 6.0);
      if (lighting_.active) light *= lighting_.at(pf_.o.x() + t * d.x(), pf_.o.y() + t * d.y());
      const Span span{j0, j1, m_per_px, light};
      switch (s.kind) {
        case Kind::kWall:
        case Kind::kBoxFace:
          if (s.kind == Kind::kBoxFace && d.dot(s.outward) > 0) {
            // Seen from inside: only the part above the near face shows, i.e. the box top.
            const float v = static_cast<float>(std::min(1.0, s.intensity * 1.2) * light);
            for (int j = j0; j <= j1; ++j) col[j] = v;
          } else {
            shadeFace(s, hit, span, col);
          }
          break;
        case Kind::kFin: {
          const float v = static_cast<float>(s.intensity * s.shade * light);
          for (int j = j0; j <= j1; ++j) col[j] = v;
          break;
        }
        case Kind::kBody:
          shadeBody(s, hit, span, col);
          break;
        case Kind::kHelix:
          shadeHelix(s, hit, span, col);
          break;
      }
    }
  }

  // Rows j0..j1 of a hit at m_per_px metres per pixel, lit by `light`.
  struct Span {
    int j0, j1;
    double m_per_px, light;
  };

  void shadeFace(const Surface& s, const Hit& hit, const Span& sp, float* col) const {
    const double shade = s.shade * sp.light;
    const Poster* poster = nullptr;
    if (s.wall) {
      for (const auto& p : s.wall->posters) {
        if (hit.s >= p.at && hit.s < p.at + p.width) poster = &p;
      }
    }
    // The poster's picture and mip level are fixed along the column.
    const Texture* pt = poster ? world_.textures->find(poster->texture) : nullptr;
    const int pl = pt ? pt->levelFor(pt->height() / poster->height * sp.m_per_px) : 0;
    int lvl = 0;
    double per_m_u = 0, per_m_v = 0;
    if (s.tex) {
      per_m_v = s.tex->height() / s.tex_h_m;
      per_m_u = s.tex->width() / s.tex_w_m;
      lvl = s.tex->levelFor(per_m_v * sp.m_per_px);
    }
    const double scale = s.intensity / 0.6;
    for (int j = sp.j0; j <= sp.j1; ++j) {
      const double z = h_ - (j - k_.cy) * sp.m_per_px;
      double v;
      if (poster && z >= poster->bottom && z < poster->bottom + poster->height) {
        const double fu = (hit.s - poster->at) / poster->width;
        const double fv = 1.0 - (z - poster->bottom) / poster->height;
        const double edge =
            std::min(std::min(fu, 1 - fu) * poster->width, std::min(fv, 1 - fv) * poster->height);
        if (edge < 0.012) {
          v = 0.12;  // frame
        } else {
          const double pv = pt->sample(fu * pt->width(), fv * pt->height(), pl);
          v = 0.5 + poster->contrast * (pv - 0.5);
        }
        v *= shade;
      } else if (s.tex) {
        v = shade * scale * s.tex->sample(hit.s * per_m_u, -z * per_m_v, lvl);
      } else {
        v = shade * s.intensity;
      }
      col[j] = static_cast<float>(v);
    }
  }

  void shadeBody(const Surface& s, const Hit& hit, const Span& sp, float* col) const {
    // Lambert-like shading across the cylinder.
    const double wa = hit.s + s.heading;
    const double lam = 0.6 + 0.4 * std::max(0.0, std::cos(wa) * light_c_ + std::sin(wa) * light_s_);
    if (s.tex) {
      // A person: the texture wrapped around the cylinder, tiled upwards from the floor.
      const double per_m_v = s.tex->height() / s.tex_h_m;
      const double per_m_u = s.tex->width() / s.tex_w_m;
      const int lvl = s.tex->levelFor(per_m_v * sp.m_per_px);
      const double arc = (hit.s + common::kPi) * s.radius;
      const double scale = s.intensity / 0.6 * lam * sp.light;
      for (int j = sp.j0; j <= sp.j1; ++j) {
        const double z = h_ - (j - k_.cy) * sp.m_per_px;
        col[j] = static_cast<float>(scale * s.tex->sample(arc * per_m_u, -z * per_m_v, lvl));
      }
      return;
    }
    const float v = static_cast<float>(s.intensity * lam * sp.light);
    for (int j = sp.j0; j <= sp.j1; ++j) col[j] = v;
    // A lighter band around the body's top edge makes it read as a robot.
    const int jt = std::max(0, static_cast<int>(std::ceil(k_.cy + (h_ - s.top) / sp.m_per_px)));
    const int jb =
        std::min(sp.j1, static_cast<int>(std::floor(k_.cy + (h_ - s.top + 0.03) / sp.m_per_px)));
    for (int j = jt; j <= jb; ++j) col[j] = static_cast<float>(0.55 * lam * sp.light);
  }

  void shadeHelix(const Surface& s, const Hit& hit, const Span& sp, float* col) const {
    const double wa = hit.s + s.heading;
    const double lam =
        0.75 + 0.25 * std::max(0.0, std::cos(wa) * light_c_ + std::sin(wa) * light_s_);
    const double zh = helix_.helixHeightAt(hit.s);
    // The dark bands (heights), merged where they overlap.
    std::vector<std::pair<double, double>> dark;
    dark.emplace_back(zh - 0.5 * helix_.helix_band, zh + 0.5 * helix_.helix_band);
    for (const auto& st : helix_.stripes) dark.emplace_back(st[0], st[1]);
    std::sort(dark.begin(), dark.end());
    std::vector<std::pair<double, double>> merged;
    for (const auto& d : dark) {
      if (!merged.empty() && d.first <= merged.back().second) {
        merged.back().second = std::max(merged.back().second, d.second);
      } else {
        merged.push_back(d);
      }
    }
    // A pixel integrates the light over its height: an edge inside it gives a grey between the
    // two (a sensor does; one sample per pixel puts every edge on the pixel grid).
    for (int j = sp.j0; j <= sp.j1; ++j) {
      const double z = h_ - (j - k_.cy) * sp.m_per_px;
      const double lo = z - 0.5 * sp.m_per_px, hi = z + 0.5 * sp.m_per_px;
      double covered = 0.0;
      for (const auto& d : merged)
        covered += std::max(0.0, std::min(hi, d.second) - std::max(lo, d.first));
      const double f = sp.m_per_px > 0.0 ? std::min(1.0, covered / sp.m_per_px) : 0.0;
      col[j] = static_cast<float>((0.92 - 0.84 * f) * lam * sp.light);
    }
  }

  const World& world_;
  const Appearance& app_;
  const common::CameraIntrinsics k_;
  const int w_, h_px_;
  const double h_;  // m, the view's height above the floor
  const std::vector<Surface> surfaces_;
  const Lighting lighting_;
  const Texture* floor_tex_;
  const double light_c_, light_s_;
  const common::HelixTarget helix_;
  PlanFrame pf_;
  Eigen::Vector2d right_;
  std::vector<double> xr_, row_t_, row_shade_;
  std::vector<std::vector<Hit>> cols_;
};

}  // namespace

cv::Mat renderLevelRadiance(const World& world, const LevelView& view,
                            const std::vector<RobotBody>& robots, double time_s) {
  std::vector<RobotBody> bodies = robots;
  for (const RobotBody& p : peopleAt(world, time_s)) bodies.push_back(p);
  return LevelRasterizer(world, view, bodies).render();
}

}  // namespace tether::sim
