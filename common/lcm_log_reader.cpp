#include "common/lcm_log_reader.h"

#include <cstdio>
#include <stdexcept>

#include "common/lcm_log_check.h"

namespace tether::common {

namespace {
constexpr unsigned char kMagic[4] = {0xED, 0xA1, 0xDA, 0x01};  // LCM event sync word, big endian
}

LcmLogReader::LcmLogReader(const std::string& path)
    : path_(path), log_(std::make_unique<lcm::LogFile>(path, "r")) {
  if (!log_->good()) throw std::runtime_error("cannot read LCM log '" + path + "'");
  FILE* f = log_->getFilePtr();
  std::fseek(f, 0, SEEK_END);
  size_ = std::ftell(f);
  std::fseek(f, 0, SEEK_SET);
}

long LcmLogReader::position() const { return std::ftell(log_->getFilePtr()); }

const lcm::LogEvent* LcmLogReader::next() {
  FILE* f = log_->getFilePtr();
  while (true) {
    const long before = std::ftell(f);
    if (before < 0 || before >= size_) return nullptr;
    if (common::nextLogEventFits(f)) {
      if (const lcm::LogEvent* ev = log_->readNextEvent()) return ev;
    }
    // LogFile gave up before the end: skip to the next header after the failed one.
    ++damaged_;
    const bool found = resync(before + 1);
    last_damage_ = "damaged log data at byte " + std::to_string(before) +
                   (found ? ", resumed at byte " + std::to_string(std::ftell(f))
                          : ", nothing readable after it");
    if (!found) return nullptr;
  }
}

bool LcmLogReader::resync(long from) {
  FILE* f = log_->getFilePtr();
  if (std::fseek(f, from, SEEK_SET) != 0) return false;
  int matched = 0;
  long pos = from;
  int c;
  while ((c = std::fgetc(f)) != EOF) {
    ++pos;
    if (static_cast<unsigned char>(c) == kMagic[matched]) {
      if (++matched == 4) return std::fseek(f, pos - 4, SEEK_SET) == 0;
    } else {
      matched = static_cast<unsigned char>(c) == kMagic[0] ? 1 : 0;
    }
  }
  std::fseek(f, size_, SEEK_SET);
  return false;
}

}  // namespace tether::common
