#pragma once
// Reads parameters from a YAML mapping into plain structs. Every key that the reader does not
// consume is an error (a typo must not silently fall back to a default), and so is a wrong type
// or an out-of-range value. Errors name the file, the key path and the value.
//
//   ParamReader r = ParamReader::fromFile("sim/worlds/tiny.yaml");
//   r.read("speed", params.speed, 0.0, 100.0);   // optional: keeps the default when absent
//   ParamReader laser = r.child("laser");        // optional mapping
//   ...
//   r.finish();                                  // throws on unknown keys, recursively

#include <yaml-cpp/yaml.h>

#include <limits>
#include <memory>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

namespace tether::common {

class ParamError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class ParamReader {
 public:
  // `source` names where the node came from (a file name) for error messages.
  ParamReader(YAML::Node node, std::string source, std::string path = "");
  static ParamReader fromFile(const std::string& file);
  static ParamReader fromString(const std::string& yaml, const std::string& source);

  bool has(const std::string& key) const;
  // The node at `key`, marked consumed (for lists and custom parsing).
  YAML::Node raw(const std::string& key);
  // A nested mapping; an absent key gives an empty reader. Must itself be finished (finish()
  // recurses into children created here).
  ParamReader& child(const std::string& key);
  // A list of mappings (e.g. walls); each element is a reader finished with this one.
  std::vector<ParamReader*> list(const std::string& key);

  // Optional scalars: the value is left unchanged when the key is absent.
  void read(const std::string& key, double& value, double min = -kInf, double max = kInf);
  void read(const std::string& key, int& value, int min = std::numeric_limits<int>::min(),
            int max = std::numeric_limits<int>::max());
  void read(const std::string& key, bool& value);
  void read(const std::string& key, std::string& value);
  void read(const std::string& key, std::vector<double>& value);
  // Required variants throw when the key is absent.
  template <typename T, typename... Range>
  void require(const std::string& key, T& value, Range... range) {
    if (!has(key)) fail(key, "is required but missing");
    read(key, value, range...);
  }

  // Throws if any key of this mapping (or of a child) was never read.
  void finish() const;

  // An error about `key` of this mapping: "file: key 'a.b' <what>".
  [[noreturn]] void fail(const std::string& key, const std::string& what) const;
  std::string keyPath(const std::string& key) const;
  const std::string& source() const { return source_; }
  const YAML::Node& node() const { return node_; }

 private:
  static constexpr double kInf = std::numeric_limits<double>::infinity();
  std::string scalarText(const std::string& key) const;

  YAML::Node node_;
  std::string source_;
  std::string path_;
  std::set<std::string> used_;
  std::vector<std::unique_ptr<std::pair<std::string, ParamReader>>> children_;
};

}  // namespace tether::common
