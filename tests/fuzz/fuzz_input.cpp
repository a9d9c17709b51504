#include "tests/fuzz/fuzz_input.h"

#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <stdexcept>

namespace tether::fuzz {

std::vector<std::string> splitParts(const std::string& input, size_t parts) {
  std::vector<std::string> out;
  const std::string sep = kPartSeparator;
  size_t from = 0;
  while (out.size() + 1 < parts) {
    const size_t at = input.find(sep, from);
    if (at == std::string::npos) break;
    out.push_back(input.substr(from, at - from));
    from = at + sep.size();
  }
  out.push_back(from <= input.size() ? input.substr(from) : std::string());
  out.resize(parts);
  return out;
}

const std::string& scratchDir() {
  // Never destroyed: the exit handler that removes the directory runs after static destructors.
  static const std::string* const dir = [] {
    const char* tmp = std::getenv("TMPDIR");
    const std::filesystem::path d = std::filesystem::path(tmp && *tmp ? tmp : "/tmp") /
                                    ("tether-fuzz-" + std::to_string(getpid()));
    std::filesystem::create_directories(d);
    return new std::string(d.string());
  }();
  static const bool removed_at_exit = [] {
    // A harness killed by a crash leaves the directory for the report.
    return std::atexit([] {
             std::error_code ec;
             std::filesystem::remove_all(*dir, ec);
           }) == 0;
  }();
  (void)removed_at_exit;
  return *dir;
}

std::string writeScratchFile(const std::string& name, const std::string& bytes) {
  const std::string path = scratchDir() + "/" + name;
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  if (!out) throw std::runtime_error("cannot write fuzz scratch file " + path);
  return path;
}

}  // namespace tether::fuzz
