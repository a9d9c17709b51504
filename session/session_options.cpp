#include "session/session_options.h"

#include <filesystem>
#include <fstream>
#include <stdexcept>

namespace tether::session {

namespace fs = std::filesystem;

namespace {
// A file named relative to where the launcher ran, made absolute; names that are no file (a
// world's name, "world", "") are kept.
std::string absoluteIfFile(const std::string& name) {
  std::error_code ec;
  if (name.empty() || !fs::exists(name, ec)) return name;
  return fs::absolute(name, ec).lexically_normal().string();
}
}  // namespace

void saveSessionOptions(const SessionOptions& o, const std::string& dir) {
  SessionOptions kept = o;
  for (std::string* f : {&kept.world_name, &kept.map_file, &kept.localize_params, &kept.floor_plan,
                         &kept.faults_file, &kept.auth_key})
    *f = absoluteIfFile(*f);
  const fs::path path = fs::path(dir) / kOptionsFile;
  std::ofstream out(path);
  out << nlohmann::json(kept).dump(2) << "\n";
  if (!out) throw std::runtime_error("cannot write " + path.string());
}

SessionOptions loadSessionOptions(const std::string& dir) {
  const fs::path path = fs::path(dir) / kOptionsFile;
  std::ifstream in(path);
  if (!in)
    throw std::runtime_error("'" + dir + "' holds no " + kOptionsFile +
                             ": not a session tether-session started (or one from before "
                             "sessions could be resumed)");
  try {
    return nlohmann::json::parse(in).get<SessionOptions>();
  } catch (const nlohmann::json::exception& e) {
    throw std::runtime_error(path.string() + ": " + e.what());
  }
}

}  // namespace tether::session
