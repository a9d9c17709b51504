#pragma once
// Little-endian binary encoding of tether's file formats (the landmark map, the feature map): a
// writer of fixed-width integers and IEEE-754 binary64 doubles, and a reader that checks every
// read against the bytes left and throws Error naming the file, the field, its context and the
// byte offset of what is wrong.

#include <cmath>
#include <cstdint>
#include <cstring>
#include <sstream>
#include <string>
#include <vector>

namespace tether::common {

class BinaryWriter {
 public:
  void bytes(const void* p, size_t n) {
    const auto* b = static_cast<const uint8_t*>(p);
    buf.insert(buf.end(), b, b + n);
  }
  void u32(uint32_t v) {
    for (int i = 0; i < 4; ++i) buf.push_back(static_cast<uint8_t>(v >> (8 * i)));
  }
  void i32(int32_t v) { u32(static_cast<uint32_t>(v)); }
  void u64(uint64_t v) {
    for (int i = 0; i < 8; ++i) buf.push_back(static_cast<uint8_t>(v >> (8 * i)));
  }
  void f64(double v) {
    uint64_t u;
    std::memcpy(&u, &v, 8);
    u64(u);
  }
  std::vector<uint8_t> buf;
};

template <class Error>
class BinaryReader {
 public:
  // Reads bytes [begin, end) of `b`; `file` starts every message, e.g. "map file 'lab.tlm'".
  BinaryReader(const std::vector<uint8_t>& b, size_t begin, size_t end, std::string file)
      : b_(b), pos_(begin), end_(end), file_(std::move(file)) {}
  std::string where;  // context for messages, e.g. "heading 1 landmark 3"

  [[noreturn]] void fail(const std::string& field, const std::string& what) const {
    std::ostringstream s;
    s << file_ << ": " << (where.empty() ? "" : where + ": ") << "field '" << field << "' " << what
      << " (at byte " << pos_ << ")";
    throw Error(s.str());
  }
  void need(size_t n, const std::string& field) {
    if (end_ - pos_ < n)
      fail(field, "is cut off: needs " + std::to_string(n) + " bytes, " +
                      std::to_string(end_ - pos_) + " left — the file is truncated");
  }
  uint32_t u32(const std::string& field) {
    need(4, field);
    uint32_t v = 0;
    for (int i = 0; i < 4; ++i) v |= static_cast<uint32_t>(b_[pos_ + i]) << (8 * i);
    pos_ += 4;
    return v;
  }
  int32_t i32(const std::string& field) { return static_cast<int32_t>(u32(field)); }
  uint64_t u64(const std::string& field) {
    need(8, field);
    uint64_t v = 0;
    for (int i = 0; i < 8; ++i) v |= static_cast<uint64_t>(b_[pos_ + i]) << (8 * i);
    pos_ += 8;
    return v;
  }
  double f64(const std::string& field) {
    const uint64_t u = u64(field);
    double v;
    std::memcpy(&v, &u, 8);
    if (!std::isfinite(v)) {
      pos_ -= 8;
      fail(field, "is not a finite number (" + std::to_string(v) + ")");
    }
    return v;
  }
  double positive(const std::string& field) {
    const double v = f64(field);
    if (!(v > 0.0)) {
      pos_ -= 8;
      fail(field, "= " + std::to_string(v) + ", expected > 0");
    }
    return v;
  }
  double atLeast(const std::string& field, double lo, bool strict) {
    const double v = f64(field);
    if (strict ? !(v > lo) : !(v >= lo)) {
      pos_ -= 8;
      fail(field,
           "= " + std::to_string(v) + ", expected " + (strict ? "> " : ">= ") + std::to_string(lo));
    }
    return v;
  }
  int32_t range(const std::string& field, int32_t lo, int32_t hi) {
    const int32_t v = i32(field);
    if (v < lo || v > hi) {
      pos_ -= 4;
      fail(field, "= " + std::to_string(v) + ", expected " + std::to_string(lo) + ".." +
                      std::to_string(hi));
    }
    return v;
  }
  // A count of at most max_count elements of at least min_bytes_each, checked against what is
  // left (garbage counts must not drive allocations).
  uint32_t count(const std::string& field, size_t min_bytes_each, uint32_t max_count) {
    const uint32_t v = u32(field);
    if (v > max_count || static_cast<uint64_t>(v) * min_bytes_each > end_ - pos_) {
      pos_ -= 4;
      fail(field, "= " + std::to_string(v) + " does not fit in the " +
                      std::to_string(end_ - pos_ - 4) +
                      " bytes that follow (truncated or corrupt)");
    }
    return v;
  }
  void raw(void* out, size_t n, const std::string& field) {
    need(n, field);
    std::memcpy(out, b_.data() + pos_, n);
    pos_ += n;
  }
  size_t pos() const { return pos_; }
  size_t end() const { return end_; }
  size_t left() const { return end_ - pos_; }

 private:
  const std::vector<uint8_t>& b_;
  size_t pos_, end_;
  std::string file_;
};

}  // namespace tether::common
