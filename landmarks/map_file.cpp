#include "landmarks/map_file.h"

#include <Eigen/LU>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iterator>
#include <set>
#include <sstream>

#include "common/binary_codec.h"

namespace tether::landmarks {
namespace {

// Header: magic line, u32 version, u32 byte-order mark, u64 payload size. Then payload, u32 CRC.
const std::string kMagic = std::string(kMapFormatName) + "\n";
constexpr uint32_t kByteOrderMark = 0x01020304u;
constexpr size_t kHeaderSize = 20 + 4 + 4 + 8;  // magic is 20 bytes
constexpr uint32_t kMaxCount = 1u << 24;        // guards allocations against garbage counts

using Writer = common::BinaryWriter;

// Every read checked against what is left; errors name the map file.
class Reader : public common::BinaryReader<MapFileError> {
 public:
  Reader(const std::vector<uint8_t>& b, size_t begin, size_t end, const std::string& name)
      : BinaryReader(b, begin, end, "map file '" + name + "'") {}
  uint32_t count(const std::string& field, size_t min_bytes_each) {
    return BinaryReader::count(field, min_bytes_each, kMaxCount);
  }
};

void checkWritable(bool ok, const std::string& what) {
  if (!ok) throw MapFileError("serializeMap: refusing to write an invalid map: " + what);
}

bool finite2(const Eigen::Vector2d& v) { return v.allFinite(); }

constexpr uint32_t kMaxSourceBytes = 4096;

// Version 2: u32 present; if 1: i32 width, height, f64 fx, fy, cx, cy, k1, k2, p1, p2, k3,
// rms_px, i32 views, u32 source length, source bytes.
void writeCalibration(Writer& w, const LandmarkMap& map) {
  w.u32(map.calibration ? 1u : 0u);
  if (!map.calibration) return;
  const common::CameraCalibration& k = *map.calibration;
  checkWritable(k.valid() && k.width == map.camera.width && k.height == map.camera.height,
                "the calibration must be valid and of the camera's size");
  w.i32(k.width);
  w.i32(k.height);
  for (double v : {k.intrinsics.fx, k.intrinsics.fy, k.intrinsics.cx, k.intrinsics.cy}) {
    checkWritable(std::isfinite(v), "calibration intrinsics not finite");
    w.f64(v);
  }
  for (double v : k.distortion) {
    checkWritable(std::isfinite(v), "calibration distortion not finite");
    w.f64(v);
  }
  w.f64(k.rms_px);
  w.i32(k.views);
  const std::string src = k.source.substr(0, kMaxSourceBytes);
  w.u32(static_cast<uint32_t>(src.size()));
  w.bytes(src.data(), src.size());
}

std::optional<common::CameraCalibration> readCalibration(Reader& r, const CameraInfo& camera) {
  const uint32_t present = r.u32("calibration.present");
  if (present == 0) return std::nullopt;
  if (present != 1)
    r.fail("calibration.present", "= " + std::to_string(present) + ", expected 0 or 1");
  common::CameraCalibration k;
  k.width = r.range("calibration.width", camera.width, camera.width);
  k.height = r.range("calibration.height", camera.height, camera.height);
  k.intrinsics.fx = r.positive("calibration.fx");
  k.intrinsics.fy = r.positive("calibration.fy");
  k.intrinsics.cx = r.f64("calibration.cx");
  k.intrinsics.cy = r.f64("calibration.cy");
  for (double& d : k.distortion) d = r.f64("calibration.distortion");
  k.rms_px = r.f64("calibration.rms_px");
  k.views = r.range("calibration.views", 0, 1 << 30);
  const uint32_t n = r.count("calibration.source_length", 1);
  if (n > kMaxSourceBytes) r.fail("calibration.source_length", "exceeds 4096 bytes");
  k.source.resize(n);
  r.raw(k.source.data(), n, "calibration.source");
  return k;
}

}  // namespace

uint32_t crc32(const uint8_t* data, size_t size) {
  static const std::array<uint32_t, 256> table = [] {
    std::array<uint32_t, 256> t{};
    for (uint32_t i = 0; i < 256; ++i) {
      uint32_t c = i;
      for (int k = 0; k < 8; ++k) c = (c & 1u) ? 0xEDB88320u ^ (c >> 1) : c >> 1;
      t[i] = c;
    }
    return t;
  }();
  uint32_t c = 0xFFFFFFFFu;
  for (size_t i = 0; i < size; ++i) c = table[(c ^ data[i]) & 0xFFu] ^ (c >> 8);
  return c ^ 0xFFFFFFFFu;
}

std::vector<uint8_t> serializeMap(const LandmarkMap& map) {
  checkWritable(map.camera.valid(), "camera intrinsics/resolution not set");
  map.attention.validate();
  map.tracking.validate();
  const int side = 2 * map.tracking.patch_half + 1;
  Writer w;
  const CameraInfo& c = map.camera;
  w.i32(c.width);
  w.i32(c.height);
  for (double v : {c.fx, c.fy, c.cx, c.cy}) w.f64(v);
  writeCalibration(w, map);
  const AttentionParams& a = map.attention;
  for (double v :
       {a.presmooth_sigma_px, a.density_radius_px, a.threshold_sigmas, a.min_separation_px})
    w.f64(v);
  w.i32(a.border_px);
  w.i32(a.max_candidates);
  const TrackingParams& t = map.tracking;
  w.i32(t.patch_half);
  w.i32(t.search_radius);
  w.i32(t.wide_search_radius);
  w.f64(t.min_correlation);
  w.i32(t.neighbours);
  w.f64(t.neighbour_radius);
  w.i32(t.max_prototypes);
  w.u32(static_cast<uint32_t>(map.headings.size()));
  for (const HeadingMap& h : map.headings) {
    const PoseBounds& b = h.bounds;
    checkWritable(std::isfinite(h.reference_theta) && std::isfinite(b.x_min) &&
                      std::isfinite(b.x_max) && std::isfinite(b.y_min) && std::isfinite(b.y_max) &&
                      b.x_min <= b.x_max && b.y_min <= b.y_max,
                  "heading " + std::to_string(h.heading_id) + " bounds or reference heading");
    w.i32(h.heading_id);
    w.f64(h.reference_theta);
    for (double v : {b.x_min, b.x_max, b.y_min, b.y_max}) w.f64(v);
    w.i32(h.training_images);
    w.u32(static_cast<uint32_t>(h.landmarks.size()));
    for (const LandmarkModel& l : h.landmarks) {
      const std::string who =
          "heading " + std::to_string(h.heading_id) + " landmark " + std::to_string(l.id);
      const RbfModel& r = l.rbf;
      checkWritable(r.size() > 0 && r.inputDim() == 2 && r.outputDim() == 2,
                    who + ": model must map 2 inputs to 2 outputs");
      checkWritable(r.centres().allFinite() && r.weights().allFinite() && r.bias().allFinite() &&
                        l.cv_covariance.allFinite() && finite2(l.prototype_uv),
                    who + ": non-finite values");
      w.i32(l.id);
      w.i32(l.observation_count);
      w.f64(l.prototype_uv.x());
      w.f64(l.prototype_uv.y());
      w.f64(r.sigma());
      w.f64(r.lambda());
      for (int k = 0; k < 4; ++k) w.f64(l.cv_covariance(k / 2, k % 2));
      w.u32(static_cast<uint32_t>(r.size()));
      w.u32(2);
      w.u32(2);
      w.f64(r.bias()(0));
      w.f64(r.bias()(1));
      for (int i = 0; i < r.size(); ++i)
        for (int d = 0; d < 2; ++d) w.f64(r.centres()(i, d));
      for (int i = 0; i < r.size(); ++i)
        for (int d = 0; d < 2; ++d) w.f64(r.weights()(i, d));
      w.u32(static_cast<uint32_t>(l.templates.size()));
      for (const LandmarkTemplate& tp : l.templates) {
        checkWritable(tp.patch.type() == CV_8UC1 && tp.patch.rows == side && tp.patch.cols == side,
                      who + ": template patch must be 8-bit " + std::to_string(side) + "x" +
                          std::to_string(side));
        checkWritable(
            std::isfinite(tp.x) && std::isfinite(tp.y) && std::isfinite(tp.theta) && finite2(tp.uv),
            who + ": non-finite template pose");
        for (double v : {tp.x, tp.y, tp.theta, tp.uv.x(), tp.uv.y()}) w.f64(v);
        const cv::Mat p = tp.patch.isContinuous() ? tp.patch : tp.patch.clone();
        w.bytes(p.data, p.total());
      }
    }
  }
  Writer out;
  out.bytes(kMagic.data(), kMagic.size());
  out.u32(kMapFormatVersion);
  out.u32(kByteOrderMark);
  out.u64(w.buf.size());
  out.bytes(w.buf.data(), w.buf.size());
  out.u32(crc32(w.buf.data(), w.buf.size()));
  return out.buf;
}

namespace {

struct MapHeader {
  uint32_t version;
  uint64_t payload;
};

// Checks the magic line, version, byte-order mark and announced payload size against the file.
MapHeader readHeader(const std::vector<uint8_t>& bytes, const std::string& name,
                     const std::string& pre) {
  if (bytes.size() < kMagic.size() ||
      std::memcmp(bytes.data(), kMagic.data(), kMagic.size()) != 0) {
    throw MapFileError(pre + "not a " + kMapFormatName + " file (the first line must read '" +
                       kMapFormatName + "')");
  }
  Reader hdr(bytes, kMagic.size(), bytes.size(), name);
  const uint32_t version = hdr.u32("version");
  if (version != 1 && version != kMapFormatVersion) {
    throw MapFileError(pre + "format version " + std::to_string(version) +
                       ", this program reads version 1 (no calibration) and version " +
                       std::to_string(kMapFormatVersion));
  }
  if (hdr.u32("byte_order") != kByteOrderMark) {
    throw MapFileError(pre + "byte-order mark is wrong (corrupt header)");
  }
  const uint64_t payload = hdr.u64("payload_size");
  if (bytes.size() < kHeaderSize + 4 || payload > bytes.size() - kHeaderSize - 4) {
    throw MapFileError(pre + "truncated: the header announces " + std::to_string(payload) +
                       " payload bytes plus a 4-byte checksum, but only " +
                       std::to_string(bytes.size() < kHeaderSize ? 0 : bytes.size() - kHeaderSize) +
                       " bytes follow the header");
  }
  if (payload < bytes.size() - kHeaderSize - 4) {
    throw MapFileError(pre + std::to_string(bytes.size() - kHeaderSize - 4 - payload) +
                       " unexpected bytes after the checksum");
  }
  return {version, payload};
}

// Camera, optional calibration (version 2), attention and tracking parameters, validated.
void readCameraAndParams(Reader& r, uint32_t version, const std::string& pre, LandmarkMap& map) {
  CameraInfo& c = map.camera;
  c.width = r.range("camera.width", 1, 100000);
  c.height = r.range("camera.height", 1, 100000);
  c.fx = r.positive("camera.fx");
  c.fy = r.positive("camera.fy");
  c.cx = r.f64("camera.cx");
  c.cy = r.f64("camera.cy");
  if (version >= 2) map.calibration = readCalibration(r, c);
  AttentionParams& a = map.attention;
  a.presmooth_sigma_px = r.f64("attention.presmooth_sigma_px");
  a.density_radius_px = r.f64("attention.density_radius_px");
  a.threshold_sigmas = r.f64("attention.threshold_sigmas");
  a.min_separation_px = r.f64("attention.min_separation_px");
  a.border_px = r.i32("attention.border_px");
  a.max_candidates = r.i32("attention.max_candidates");
  TrackingParams& t = map.tracking;
  t.patch_half = r.i32("tracking.patch_half");
  t.search_radius = r.i32("tracking.search_radius");
  t.wide_search_radius = r.i32("tracking.wide_search_radius");
  t.min_correlation = r.f64("tracking.min_correlation");
  t.neighbours = r.i32("tracking.neighbours");
  t.neighbour_radius = r.f64("tracking.neighbour_radius");
  t.max_prototypes = r.i32("tracking.max_prototypes");
  try {
    a.validate();
    t.validate();
  } catch (const std::invalid_argument& e) {
    throw MapFileError(pre + e.what());
  }
}

// The RBF model's dimensions, bias, centres and weights; needs the landmark's observation count.
RbfModel readRbf(Reader& r, int observation_count, double sigma, double lambda) {
  const uint32_t n = r.count("centre_count", 32);
  if (n == 0) r.fail("centre_count", "= 0, a model needs at least one centre");
  const uint32_t din = r.u32("input_dim");
  const uint32_t dout = r.u32("output_dim");
  if (din != 2 || dout != 2) {
    r.fail("input_dim/output_dim", "= " + std::to_string(din) + "/" + std::to_string(dout) +
                                       ", version 1 models map (x, y) to (u, v): 2/2");
  }
  if (static_cast<int>(n) > observation_count) {
    r.fail("centre_count", "= " + std::to_string(n) + " exceeds observation_count " +
                               std::to_string(observation_count));
  }
  // Read before the comma initializer: one left unfinished by a throw asserts.
  const double bias_u = r.f64("bias"), bias_v = r.f64("bias");
  Eigen::VectorXd bias(2);
  bias << bias_u, bias_v;
  Eigen::MatrixXd centres(n, 2), weights(n, 2);
  for (uint32_t i = 0; i < n; ++i)
    for (int d = 0; d < 2; ++d) centres(i, d) = r.f64("centres");
  for (uint32_t i = 0; i < n; ++i)
    for (int d = 0; d < 2; ++d) weights(i, d) = r.f64("weights");
  return RbfModel::fromParts(std::move(centres), std::move(weights), std::move(bias), sigma,
                             lambda);
}

void readTemplates(Reader& r, int side, LandmarkModel& l) {
  const uint32_t nt = r.count("template_count", 40 + side * side);
  if (nt == 0) r.fail("template_count", "= 0, a landmark needs a template to be matched");
  for (uint32_t ti = 0; ti < nt; ++ti) {
    LandmarkTemplate tp;
    tp.x = r.f64("template.x");
    tp.y = r.f64("template.y");
    tp.theta = r.f64("template.theta");
    tp.uv.x() = r.f64("template.u");
    tp.uv.y() = r.f64("template.v");
    tp.patch.create(side, side, CV_8UC1);
    r.raw(tp.patch.data, static_cast<size_t>(side) * side, "template.pixels");
    l.templates.push_back(std::move(tp));
  }
}

// Landmark #li of heading h; `ids` holds the ids read so far in this heading.
LandmarkModel readLandmark(Reader& r, const HeadingMap& h, uint32_t li, const CameraInfo& camera,
                           int side, std::set<int>& ids) {
  LandmarkModel l;
  r.where = "heading " + std::to_string(h.heading_id) + " landmark #" + std::to_string(li);
  l.id = r.i32("id");
  if (!ids.insert(l.id).second) r.fail("id", "= " + std::to_string(l.id) + " repeats");
  l.observation_count = r.range("observation_count", 1, 1 << 30);
  l.prototype_uv.x() = r.f64("prototype_u");
  l.prototype_uv.y() = r.f64("prototype_v");
  const double sigma = r.positive("sigma");
  const double lambda = r.positive("lambda");
  for (int k = 0; k < 4; ++k) l.cv_covariance(k / 2, k % 2) = r.f64("cv_covariance");
  if (std::abs(l.cv_covariance(0, 1) - l.cv_covariance(1, 0)) >
          1e-9 * (1.0 + l.cv_covariance.cwiseAbs().maxCoeff()) ||
      l.cv_covariance(0, 0) < 0.0 || l.cv_covariance(1, 1) < 0.0 ||
      l.cv_covariance.determinant() < -1e-9 * (1.0 + l.cv_covariance.squaredNorm())) {
    r.fail("cv_covariance", "is not a symmetric positive semi-definite 2x2 matrix");
  }
  l.rbf = readRbf(r, l.observation_count, sigma, lambda);
  l.reference_theta = h.reference_theta;
  l.camera = camera;
  readTemplates(r, side, l);
  return l;
}

// Heading #hi with its landmarks; `heading_ids` holds the heading ids read so far.
HeadingMap readHeading(Reader& r, uint32_t hi, const CameraInfo& camera, int side,
                       std::set<int>& heading_ids) {
  HeadingMap h;
  r.where = "heading #" + std::to_string(hi);
  h.heading_id = r.i32("heading_id");
  if (!heading_ids.insert(h.heading_id).second) r.fail("heading_id", "repeats an earlier one");
  h.reference_theta = r.f64("reference_theta");
  h.bounds.x_min = r.f64("x_min");
  h.bounds.x_max = r.f64("x_max");
  h.bounds.y_min = r.f64("y_min");
  h.bounds.y_max = r.f64("y_max");
  if (h.bounds.x_min > h.bounds.x_max || h.bounds.y_min > h.bounds.y_max)
    r.fail("bounds", "are inverted (min > max)");
  h.training_images = r.range("training_images", 0, 1 << 30);
  const uint32_t nl = r.count("landmark_count", 100);
  std::set<int> ids;
  for (uint32_t li = 0; li < nl; ++li)
    h.landmarks.push_back(readLandmark(r, h, li, camera, side, ids));
  return h;
}

void checkChecksum(const std::vector<uint8_t>& bytes, const std::string& name,
                   const std::string& pre, uint64_t payload) {
  const size_t end = kHeaderSize + payload;
  const uint32_t stored = Reader(bytes, end, end + 4, name).u32("checksum");
  const uint32_t actual = crc32(bytes.data() + kHeaderSize, payload);
  if (stored != actual) {
    std::ostringstream s;
    s << pre << "checksum mismatch (stored 0x" << std::hex << stored << ", computed 0x" << actual
      << "): the file is corrupted";
    throw MapFileError(s.str());
  }
}

}  // namespace

LandmarkMap parseMap(const std::vector<uint8_t>& bytes, const std::string& name) {
  const std::string pre = "map file '" + name + "': ";
  const MapHeader header = readHeader(bytes, name, pre);
  const size_t end = kHeaderSize + header.payload;
  Reader r(bytes, kHeaderSize, end, name);

  LandmarkMap map;
  readCameraAndParams(r, header.version, pre, map);
  const int side = 2 * map.tracking.patch_half + 1;
  const uint32_t nh = r.count("heading_count", 48);
  std::set<int> heading_ids;
  for (uint32_t hi = 0; hi < nh; ++hi)
    map.headings.push_back(readHeading(r, hi, map.camera, side, heading_ids));
  r.where.clear();
  if (r.pos() != end) {
    r.fail("(end of payload)", std::to_string(end - r.pos()) +
                                   " bytes left over after the last heading: sizes disagree");
  }
  checkChecksum(bytes, name, pre, header.payload);
  return map;
}

void saveMap(const LandmarkMap& map, const std::string& file) {
  const std::vector<uint8_t> bytes = serializeMap(map);
  // Write to a temporary name and rename, so a reader never sees half a map.
  const std::string tmp = file + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw MapFileError("cannot open '" + tmp + "' for writing");
    out.write(reinterpret_cast<const char*>(bytes.data()),
              static_cast<std::streamsize>(bytes.size()));
    if (!out) throw MapFileError("writing '" + tmp + "' failed");
  }
  if (std::rename(tmp.c_str(), file.c_str()) != 0) {
    throw MapFileError("cannot rename '" + tmp + "' to '" + file + "'");
  }
}

LandmarkMap loadMap(const std::string& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw MapFileError("map file '" + file + "': cannot be opened");
  const std::vector<uint8_t> bytes((std::istreambuf_iterator<char>(in)),
                                   std::istreambuf_iterator<char>());
  return parseMap(bytes, file);
}

}  // namespace tether::landmarks
