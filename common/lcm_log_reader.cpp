#include "common/lcm_log_reader.h"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <stdexcept>

#include "common/lcm_log_check.h"

namespace tether::common {

namespace {
constexpr unsigned char kMagic[4] = {0xED, 0xA1, 0xDA, 0x01};  // LCM event sync word, big endian
}

std::vector<std::string> logParts(const std::string& path) {
  std::vector<std::string> parts{path};
  std::error_code ec;
  for (std::string next = nextLogPart(path); std::filesystem::exists(next, ec);
       next = nextLogPart(next))
    parts.push_back(next);
  return parts;
}

std::string nextLogPart(const std::string& part) {
  // NAME.K -> NAME.(K+1); NAME -> NAME.1 (K: digits after the last dot).
  auto next = [](const std::string& name) {
    const size_t dot = name.rfind('.');
    const std::string k = dot == std::string::npos ? "" : name.substr(dot + 1);
    const bool numbered =
        !k.empty() && k.size() < 10 &&
        std::all_of(k.begin(), k.end(), [](char c) { return c >= '0' && c <= '9'; });
    return numbered ? name.substr(0, dot + 1) + std::to_string(std::stol(k) + 1) : name + ".1";
  };
  const std::string ext = ".lcmlog";
  const bool lcmlog =
      part.size() > ext.size() && part.compare(part.size() - ext.size(), ext.size(), ext) == 0;
  return lcmlog ? next(part.substr(0, part.size() - ext.size())) + ext : next(part);
}

LcmLogReader::LcmLogReader(const std::string& path) : parts_(logParts(path)) {
  for (const auto& p : parts_) {
    std::error_code ec;
    const auto bytes = std::filesystem::file_size(p, ec);
    if (!ec) size_ += static_cast<long>(bytes);
  }
  open(0);
}

void LcmLogReader::open(size_t index) {
  auto log = std::make_unique<lcm::LogFile>(parts_[index], "r");
  if (!log->good()) throw std::runtime_error("cannot read LCM log '" + parts_[index] + "'");
  if (log_) before_part_ += part_size_;
  log_ = std::move(log);
  part_ = index;
  FILE* f = log_->getFilePtr();
  std::fseek(f, 0, SEEK_END);
  part_size_ = std::ftell(f);
  std::fseek(f, 0, SEEK_SET);
}

long LcmLogReader::position() const { return before_part_ + std::ftell(log_->getFilePtr()); }

const lcm::LogEvent* LcmLogReader::next() {
  while (true) {
    FILE* f = log_->getFilePtr();
    const long before = std::ftell(f);
    if (before < 0 || before >= part_size_) {
      if (part_ + 1 >= parts_.size()) return nullptr;
      open(part_ + 1);
      continue;
    }
    if (common::nextLogEventFits(f)) {
      if (const lcm::LogEvent* ev = log_->readNextEvent()) return ev;
    }
    // LogFile gave up before the end: skip to the next header after the failed one.
    ++damaged_;
    const bool found = resync(before + 1);
    last_damage_ = "damaged log data in '" + parts_[part_] + "' at byte " + std::to_string(before) +
                   (found ? ", resumed at byte " + std::to_string(std::ftell(f))
                          : ", nothing readable after it");
    if (!found && part_ + 1 >= parts_.size()) return nullptr;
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
  std::fseek(f, part_size_, SEEK_SET);
  return false;
}

}  // namespace tether::common
