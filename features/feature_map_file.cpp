#include "features/feature_map_file.h"

#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iterator>
#include <sstream>

#include "common/binary_codec.h"
#include "landmarks/map_file.h"

namespace tether::features {
namespace {

const std::string kMagic = std::string(kFeatureMapFormatName) + "\n";  // 19 bytes
constexpr uint32_t kByteOrderMark = 0x01020304u;
const size_t kHeaderSize = kMagic.size() + 4 + 4 + 8;
constexpr uint32_t kMaxPoints = 1u << 24;

using Writer = common::BinaryWriter;

// Every read checked against what is left; errors name the feature map file.
class Reader : public common::BinaryReader<FeatureMapFileError> {
 public:
  Reader(const std::vector<uint8_t>& b, size_t begin, size_t end, const std::string& name)
      : BinaryReader(b, begin, end, "feature map file '" + name + "'") {}
};

bool finitePoint(const MapPoint& p) {
  return p.position.allFinite() && std::isfinite(p.view_heading) &&
         std::isfinite(p.reprojection_px);
}

}  // namespace

std::vector<uint8_t> serializeFeatureMap(const FeatureMap& m) {
  const int bytes = descriptorBytes(m.detector.type);
  if (!m.camera.valid()) throw FeatureMapFileError("serializeFeatureMap: invalid camera");
  if (m.descriptors.rows != static_cast<int>(m.points.size()) ||
      (!m.points.empty() && (m.descriptors.cols != bytes || m.descriptors.type() != CV_8U)))
    throw FeatureMapFileError("serializeFeatureMap: " + std::to_string(m.descriptors.rows) +
                              " descriptors of " + std::to_string(m.descriptors.cols) +
                              " bytes for " + std::to_string(m.points.size()) + " points of " +
                              std::to_string(bytes));
  Writer w;
  w.i32(m.camera.width);
  w.i32(m.camera.height);
  for (double v : {m.camera.fx, m.camera.fy, m.camera.cx, m.camera.cy}) w.f64(v);
  w.f64(m.mount.height_m);
  w.f64(m.mount.tilt_rad);
  w.i32(static_cast<int32_t>(m.detector.type));
  w.i32(m.detector.max_features);
  w.f64(m.detector.sift_contrast_threshold);
  w.f64(m.detector.sift_edge_threshold);
  w.f64(m.detector.sift_sigma);
  w.i32(m.detector.orb_fast_threshold);
  w.f64(m.build_seconds);
  w.i32(m.training_images);
  w.i32(bytes);
  w.u32(static_cast<uint32_t>(m.points.size()));
  for (size_t i = 0; i < m.points.size(); ++i) {
    const MapPoint& p = m.points[i];
    if (!finitePoint(p) || p.views < 2 || p.reprojection_px < 0)
      throw FeatureMapFileError("serializeFeatureMap: point " + std::to_string(i) +
                                " is invalid (non-finite, fewer than 2 views or negative error)");
    for (int k = 0; k < 3; ++k) w.f64(p.position[k]);
    w.f64(p.view_heading);
    w.i32(p.views);
    w.f64(p.reprojection_px);
    w.bytes(m.descriptors.ptr<uint8_t>(static_cast<int>(i)), bytes);
  }
  Writer out;
  out.bytes(reinterpret_cast<const uint8_t*>(kMagic.data()), kMagic.size());
  out.u32(kFeatureMapFormatVersion);
  out.u32(kByteOrderMark);
  out.u64(w.buf.size());
  out.bytes(w.buf.data(), w.buf.size());
  out.u32(landmarks::crc32(w.buf.data(), w.buf.size()));
  return out.buf;
}

FeatureMap parseFeatureMap(const std::vector<uint8_t>& b, const std::string& name) {
  const std::string pre = "feature map file '" + name + "': ";
  if (b.size() < kHeaderSize || std::memcmp(b.data(), kMagic.data(), kMagic.size()) != 0)
    throw FeatureMapFileError(pre + "not a " + kFeatureMapFormatName +
                              " file (its first line is not '" + kFeatureMapFormatName + "')");
  Reader h(b, kMagic.size(), kHeaderSize, name);
  const uint32_t version = h.u32("version");
  if (version != kFeatureMapFormatVersion)
    throw FeatureMapFileError(pre + "field 'version' = " + std::to_string(version) +
                              ", this program reads version " +
                              std::to_string(kFeatureMapFormatVersion));
  if (h.u32("byte_order_mark") != kByteOrderMark)
    throw FeatureMapFileError(pre +
                              "field 'byte_order_mark' is not 0x01020304 (not little-endian)");
  const uint64_t payload = h.u64("payload_size");
  // (A payload size near 2^64 must not wrap round to the bytes there are.)
  if (payload > b.size() - kHeaderSize || payload + 4 != b.size() - kHeaderSize)
    throw FeatureMapFileError(pre + "field 'payload_size' = " + std::to_string(payload) +
                              " but the file holds " + std::to_string(b.size() - kHeaderSize) +
                              " bytes after the header (expected payload + 4): truncated or "
                              "trailing bytes");
  const size_t end = kHeaderSize + payload;
  Reader r(b, kHeaderSize, end, name);
  FeatureMap m;
  m.camera.width = r.range("camera.width", 1, 100000);
  m.camera.height = r.range("camera.height", 1, 100000);
  m.camera.fx = r.atLeast("camera.fx", 0.0, true);
  m.camera.fy = r.atLeast("camera.fy", 0.0, true);
  m.camera.cx = r.f64("camera.cx");
  m.camera.cy = r.f64("camera.cy");
  m.mount.height_m = r.f64("mount.height_m");
  m.mount.tilt_rad = r.f64("mount.tilt_rad");
  m.detector.type = static_cast<DetectorType>(r.range("detector.type", 0, 1));
  m.detector.max_features = r.range("detector.max_features", 0, 1 << 20);
  m.detector.sift_contrast_threshold = r.atLeast("detector.sift_contrast_threshold", 0.0, false);
  m.detector.sift_edge_threshold = r.atLeast("detector.sift_edge_threshold", 0.0, true);
  m.detector.sift_sigma = r.atLeast("detector.sift_sigma", 0.0, true);
  m.detector.orb_fast_threshold = r.range("detector.orb_fast_threshold", 0, 255);
  m.build_seconds = r.atLeast("build_seconds", 0.0, false);
  m.training_images = r.range("training_images", 0, 1 << 30);
  const int bytes = descriptorBytes(m.detector.type);
  r.range("descriptor_bytes", bytes, bytes);
  const uint32_t n = r.u32("point_count");
  const size_t each = 5 * 8 + 4 + static_cast<size_t>(bytes);
  if (n > kMaxPoints || static_cast<uint64_t>(n) * each != r.left())
    r.fail("point_count", "= " + std::to_string(n) + " points of " + std::to_string(each) +
                              " bytes do not fill the " + std::to_string(r.left()) +
                              " bytes that follow (truncated or corrupt)");
  m.points.resize(n);
  m.descriptors.create(static_cast<int>(n), bytes, CV_8U);
  for (uint32_t i = 0; i < n; ++i) {
    r.where = "point " + std::to_string(i);
    MapPoint& p = m.points[i];
    p.position.x() = r.f64("x");
    p.position.y() = r.f64("y");
    p.position.z() = r.f64("z");
    p.view_heading = r.f64("view_heading");
    p.views = r.range("views", 2, 1 << 20);
    p.reprojection_px = r.atLeast("reprojection_px", 0.0, false);
    r.raw(m.descriptors.ptr<uint8_t>(static_cast<int>(i)), bytes, "descriptor");
  }
  const uint32_t stored = Reader(b, end, end + 4, name).u32("checksum");
  const uint32_t actual = landmarks::crc32(b.data() + kHeaderSize, payload);
  if (stored != actual) {
    std::ostringstream s;
    s << pre << "checksum mismatch (stored 0x" << std::hex << stored << ", computed 0x" << actual
      << "): the file is corrupted";
    throw FeatureMapFileError(s.str());
  }
  return m;
}

void saveFeatureMap(const FeatureMap& map, const std::string& file) {
  const std::vector<uint8_t> bytes = serializeFeatureMap(map);
  const std::string tmp = file + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw FeatureMapFileError("cannot open '" + tmp + "' for writing");
    out.write(reinterpret_cast<const char*>(bytes.data()),
              static_cast<std::streamsize>(bytes.size()));
    if (!out) throw FeatureMapFileError("writing '" + tmp + "' failed");
  }
  if (std::rename(tmp.c_str(), file.c_str()) != 0)
    throw FeatureMapFileError("cannot rename '" + tmp + "' to '" + file + "'");
}

FeatureMap loadFeatureMap(const std::string& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw FeatureMapFileError("feature map file '" + file + "': cannot be opened");
  const std::vector<uint8_t> bytes((std::istreambuf_iterator<char>(in)),
                                   std::istreambuf_iterator<char>());
  return parseFeatureMap(bytes, file);
}

}  // namespace tether::features
