#pragma once
// What every fuzz harness shares: the libFuzzer entry point each harness defines, the input as
// text or bytes, its parts, and scratch files for the readers that only take a path.
//
// A harness feeds one input to the project's own reader and returns 0. The reader's documented
// error (the exception type its header names) is an expected outcome and is caught by the
// harness; anything else escaping — another exception, a sanitizer report, a crash — is a bug.

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size);

namespace tether::fuzz {

inline std::string asText(const uint8_t* data, size_t size) {
  return std::string(reinterpret_cast<const char*>(data), size);
}

inline std::vector<uint8_t> asBytes(const uint8_t* data, size_t size) {
  return std::vector<uint8_t>(data, data + size);
}

// Inputs that stand for several files hold them one after the other, separated by a form feed
// (0x0C) on a line of its own; missing parts are empty.
constexpr const char* kPartSeparator = "\n\f\n";
std::vector<std::string> splitParts(const std::string& input, size_t parts);

// This process's own scratch directory under $TMPDIR (created on first use).
const std::string& scratchDir();
// Writes `bytes` to scratchDir()/name (replacing it) and returns the path.
std::string writeScratchFile(const std::string& name, const std::string& bytes);

}  // namespace tether::fuzz
