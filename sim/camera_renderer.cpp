#include "sim/camera_renderer.h"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>
#include <stdexcept>

#include "common/angle.h"
#include "common/target_geometry.h"
#include "sim/geometry2d.h"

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

cv::Mat renderCamera(const World& world, const Pose2& camera, const CameraModel& model,
                     const std::vector<RobotBody>& robots, const RenderEffects& fx_in,
                     std::mt19937_64* rng) {
  if (std::abs(model.tilt) > 1e-12) {
    throw std::invalid_argument("renderCamera: tilt must be 0 (level camera), got " +
                                std::to_string(model.tilt));
  }
  const int W = model.width, H = model.height;
  const auto K = model.intrinsics();
  const double h = model.height_m;
  const Appearance& app = world.appearance;
  const double ceiling = app.ceiling_height;
  PlanFrame pf;
  pf.o = camera.translation();
  pf.f = Eigen::Vector2d(std::cos(camera.theta), std::sin(camera.theta));
  pf.l = Eigen::Vector2d(-pf.f.y(), pf.f.x());
  const Eigen::Vector2d right = -pf.l;

  const std::vector<Surface> surfaces = collectSurfaces(world, robots);
  std::vector<std::vector<Hit>> cols(W);
  for (auto& c : cols) c.reserve(8);
  constexpr double kNear = 1e-3;

  // Column i's ray: o + t * (f + x_i * right), t = depth along the optical axis.
  std::vector<double> xr(W);
  for (int i = 0; i < W; ++i) xr[i] = (i - K.cx) / K.fx;

  for (int si = 0; si < static_cast<int>(surfaces.size()); ++si) {
    const Surface& s = surfaces[si];
    if (s.kind == Kind::kBody || s.kind == Kind::kHelix) {
      const Eigen::Vector2d c = pf.toCam(s.a);
      const double dist = c.norm();
      if (dist <= s.radius + kNear || c.x() + s.radius < kNear) continue;
      const double g = std::atan2(c.y(), c.x()), dlt = std::asin(s.radius / dist);
      const double lo = std::max(g - dlt, -0.5 * kPi + 1e-6),
                   hi = std::min(g + dlt, 0.5 * kPi - 1e-6);
      if (lo >= hi) continue;
      // Column u = cx - fx * tan(angle); a larger angle (more to the left) is a smaller u.
      const int i0 = std::max(0, static_cast<int>(std::ceil(K.cx - K.fx * std::tan(hi))));
      const int i1 = std::min(W - 1, static_cast<int>(std::floor(K.cx - K.fx * std::tan(lo))));
      for (int i = i0; i <= i1; ++i) {
        // |(t, -t x_i) - c|^2 = r^2 in the (forward, left) frame.
        const Eigen::Vector2d d(1.0, -xr[i]);
        const double A = d.squaredNorm(), B = -2.0 * d.dot(c),
                     C = c.squaredNorm() - s.radius * s.radius;
        const double disc = B * B - 4 * A * C;
        if (disc < 0) continue;
        const double t = (-B - std::sqrt(disc)) / (2 * A);
        if (t < kNear) continue;
        const Eigen::Vector2d pw = pf.o + t * (pf.f + xr[i] * right);
        const double az = std::atan2(pw.y() - s.a.y(), pw.x() - s.a.x()) - s.heading;
        cols[i].push_back({static_cast<float>(t), static_cast<float>(az), si});
      }
      continue;
    }
    Eigen::Vector2d a = pf.toCam(s.a), b = pf.toCam(s.b);
    if (a.x() < kNear && b.x() < kNear) continue;
    // Clip to the near plane for the column range only; hits use the exact segment.
    if (a.x() < kNear) a = a + (b - a) * ((kNear - a.x()) / (b.x() - a.x()));
    if (b.x() < kNear) b = b + (a - b) * ((kNear - b.x()) / (a.x() - b.x()));
    const double ua = K.cx - K.fx * a.y() / a.x(), ub = K.cx - K.fx * b.y() / b.x();
    const int i0 = std::max(0, static_cast<int>(std::ceil(std::min(ua, ub))));
    const int i1 = std::min(W - 1, static_cast<int>(std::floor(std::max(ua, ub))));
    const Eigen::Vector2d e = s.b - s.a;
    const double len = e.norm();
    for (int i = i0; i <= i1; ++i) {
      const Eigen::Vector2d d = pf.f + xr[i] * right;
      double frac = 0;
      const auto t = raySegment(pf.o, d, s.a, s.b, &frac);
      if (!t || *t < kNear) continue;
      cols[i].push_back({static_cast<float>(*t), static_cast<float>(frac * len), si});
    }
  }

  // Column-major radiance buffer: column i occupies buf[i*H .. i*H+H).
  cv::Mat buf(W, H, CV_32F);
  const common::HelixTarget helix;
  const Texture* floor_tex = (world.textures && !app.floor_texture.empty())
                                 ? world.textures->find(app.floor_texture)
                                 : nullptr;
  const double light_c = std::cos(app.light_azimuth), light_s = std::sin(app.light_azimuth);

  // Floor and ceiling depth and distance shading depend on the row only.
  std::vector<double> row_t(H, 0.0), row_shade(H, 0.0);
  for (int j = 0; j < H; ++j) {
    const double dv = j - K.cy;
    if (dv > 1e-9) {
      row_t[j] = K.fy * h / dv;
      row_shade[j] = 0.7 + 0.3 * std::exp(-row_t[j] / 5.0);
    } else if (dv < -1e-9) {
      row_t[j] = K.fy * (ceiling - h) / -dv;
      row_shade[j] = 0.75 + 0.25 * std::exp(-row_t[j] / 6.0);
    }
  }
  const double horizon = 0.5 * (app.floor_intensity + app.ceiling_intensity);

  for (int i = 0; i < W; ++i) {
    float* col = buf.ptr<float>(i);
    const Eigen::Vector2d d = pf.f + xr[i] * right;
    for (int j = 0; j < H; ++j) {
      const double t = row_t[j];
      if (t == 0.0) {
        col[j] = static_cast<float>(horizon);
        continue;
      }
      const double px = pf.o.x() + t * d.x(), py = pf.o.y() + t * d.y();
      if (j > K.cy) {
        double v = app.floor_intensity;
        if (app.floor_tile > 0) {
          const double gx = px / app.floor_tile, gy = py / app.floor_tile;
          const double fxl = std::floor(gx), fyl = std::floor(gy);
          v *= 0.9 + 0.2 * tileHash(static_cast<long>(fxl), static_cast<long>(fyl));
          // Grout lines, faded out where a pixel covers more than the line.
          const double foot = t / K.fy / app.floor_tile;  // tile fraction per pixel
          if (foot < 0.02) {
            const double ex = std::min(gx - fxl, 1 - (gx - fxl)),
                         ey = std::min(gy - fyl, 1 - (gy - fyl));
            if (std::min(ex, ey) < 0.012) v *= 0.55 + 0.45 * foot / 0.02;
          }
        }
        if (floor_tex) {
          const double per_m = floor_tex->height() / app.floor_texture_scale;
          const int lvl = floor_tex->levelFor(per_m * t / K.fy * 1.5);
          v *= 0.5 + floor_tex->sample(px * per_m, -py * per_m, lvl);
        }
        col[j] = static_cast<float>(v * row_shade[j]);
      } else {
        double v = app.ceiling_intensity;
        if (app.ceiling_lights) {
          const double gx = px / 1.2 - std::floor(px / 1.2), gy = py / 2.4 - std::floor(py / 2.4);
          if (gx > 0.3 && gx < 0.7 && gy > 0.15 && gy < 0.85) v = 1.0;
        }
        col[j] = static_cast<float>(v * row_shade[j]);
      }
    }
    auto& hits = cols[i];
    if (hits.empty()) continue;
    std::sort(hits.begin(), hits.end(), [](const Hit& x, const Hit& y) { return x.t < y.t; });
    std::size_t n = hits.size();
    for (std::size_t k = 0; k < hits.size(); ++k) {
      if (surfaces[hits[k].surface].opaque) {
        n = k + 1;
        break;
      }
    }
    // Back to front: nearer surfaces overwrite farther ones.
    for (std::size_t k = n; k-- > 0;) {
      const Hit& hit = hits[k];
      const Surface& s = surfaces[hit.surface];
      const double t = hit.t;
      const double m_per_px = t / K.fy;
      const int j0 = std::max(0, static_cast<int>(std::ceil(K.cy + (h - s.top) / m_per_px)));
      const int j1 =
          std::min(H - 1, static_cast<int>(std::floor(K.cy + (h - s.bottom) / m_per_px)));
      if (j0 > j1) continue;
      const double light = 0.8 + 0.2 * std::exp(-t / 6.0);
      switch (s.kind) {
        case Kind::kWall:
        case Kind::kBoxFace: {
          if (s.kind == Kind::kBoxFace && d.dot(s.outward) > 0) {
            // Seen from inside: only the part above the near face shows, i.e. the box top.
            const float v = static_cast<float>(std::min(1.0, s.intensity * 1.2) * light);
            for (int j = j0; j <= j1; ++j) col[j] = v;
            break;
          }
          const double shade = s.shade * light;
          const Poster* poster = nullptr;
          if (s.wall) {
            for (const auto& p : s.wall->posters) {
              if (hit.s >= p.at && hit.s < p.at + p.width) poster = &p;
            }
          }
          // The poster's picture and mip level are fixed along the column.
          const Texture* pt = poster ? world.textures->find(poster->texture) : nullptr;
          const int pl = pt ? pt->levelFor(pt->height() / poster->height * m_per_px) : 0;
          int lvl = 0;
          double per_m_u = 0, per_m_v = 0;
          if (s.tex) {
            per_m_v = s.tex->height() / s.tex_h_m;
            per_m_u = s.tex->width() / s.tex_w_m;
            lvl = s.tex->levelFor(per_m_v * m_per_px);
          }
          const double scale = s.intensity / 0.6;
          for (int j = j0; j <= j1; ++j) {
            const double z = h - (j - K.cy) * m_per_px;
            double v;
            if (poster && z >= poster->bottom && z < poster->bottom + poster->height) {
              const double fu = (hit.s - poster->at) / poster->width;
              const double fv = 1.0 - (z - poster->bottom) / poster->height;
              const double edge = std::min(std::min(fu, 1 - fu) * poster->width,
                                           std::min(fv, 1 - fv) * poster->height);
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
          break;
        }
        case Kind::kFin: {
          const float v = static_cast<float>(s.intensity * s.shade * light);
          for (int j = j0; j <= j1; ++j) col[j] = v;
          break;
        }
        case Kind::kBody: {
          // Lambert-like shading across the cylinder.
          const double wa = hit.s + s.heading;
          const double lam =
              0.6 + 0.4 * std::max(0.0, std::cos(wa) * light_c + std::sin(wa) * light_s);
          const float v = static_cast<float>(s.intensity * lam * light);
          for (int j = j0; j <= j1; ++j) col[j] = v;
          // A lighter band around the body's top edge makes it read as a robot.
          const int jt = std::max(0, static_cast<int>(std::ceil(K.cy + (h - s.top) / m_per_px)));
          const int jb =
              std::min(j1, static_cast<int>(std::floor(K.cy + (h - s.top + 0.03) / m_per_px)));
          for (int j = jt; j <= jb; ++j) col[j] = static_cast<float>(0.55 * lam * light);
          break;
        }
        case Kind::kHelix: {
          const double wa = hit.s + s.heading;
          const double lam =
              0.75 + 0.25 * std::max(0.0, std::cos(wa) * light_c + std::sin(wa) * light_s);
          const double zh = helix.helixHeightAt(hit.s);
          for (int j = j0; j <= j1; ++j) {
            const double z = h - (j - K.cy) * m_per_px;
            bool dark = std::abs(z - zh) < 0.5 * helix.helix_band;
            for (const auto& st : helix.stripes) dark = dark || (z >= st[0] && z < st[1]);
            col[j] = static_cast<float>((dark ? 0.08 : 0.92) * lam * light);
          }
          break;
        }
      }
    }
  }

  cv::Mat img;
  cv::transpose(buf, img);
  if (fx_in.blur_px >= 1.0) {
    const int k = std::max(1, static_cast<int>(std::lround(fx_in.blur_px)));
    cv::blur(img, img, cv::Size(k, 1), cv::Point(-1, -1), cv::BORDER_REPLICATE);
  }
  cv::Mat out;
  img.convertTo(img, CV_32F, 255.0 * fx_in.gain, fx_in.offset);
  if (rng && fx_in.noise_sigma > 0) {
    cv::RNG cvrng((*rng)());
    cv::Mat noise(img.size(), CV_32F);
    cvrng.fill(noise, cv::RNG::NORMAL, 0.0, fx_in.noise_sigma);
    img += noise;
  }
  img.convertTo(out, CV_8U);  // saturates to [0, 255]
  return out;
}

}  // namespace tether::sim
