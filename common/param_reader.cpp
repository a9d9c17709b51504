#include "common/param_reader.h"

#include <cmath>
#include <sstream>

namespace tether::common {

ParamReader::ParamReader(YAML::Node node, std::string source, std::string path)
    : node_(std::move(node)), source_(std::move(source)), path_(std::move(path)) {
  if (node_ && !node_.IsNull() && !node_.IsMap()) {
    throw ParamError(source_ + ": " +
                     (path_.empty() ? std::string("document") : "key '" + path_ + "'") +
                     " must be a mapping of key: value");
  }
}

ParamReader ParamReader::fromFile(const std::string& file) {
  YAML::Node root;
  try {
    root = YAML::LoadFile(file);
  } catch (const YAML::BadFile&) {
    throw ParamError(file + ": cannot open file");
  } catch (const YAML::Exception& e) {
    throw ParamError(file + ": not valid YAML: " + e.what());
  }
  return ParamReader(root, file);
}

ParamReader ParamReader::fromString(const std::string& yaml, const std::string& source) {
  try {
    return ParamReader(YAML::Load(yaml), source);
  } catch (const YAML::Exception& e) {
    throw ParamError(source + ": not valid YAML: " + e.what());
  }
}

std::string ParamReader::keyPath(const std::string& key) const {
  return path_.empty() ? key : path_ + "." + key;
}

void ParamReader::fail(const std::string& key, const std::string& what) const {
  throw ParamError(source_ + ": key '" + keyPath(key) + "' " + what);
}

bool ParamReader::has(const std::string& key) const {
  return node_ && node_.IsMap() && node_[key] && !node_[key].IsNull();
}

YAML::Node ParamReader::raw(const std::string& key) {
  used_.insert(key);
  return has(key) ? node_[key] : YAML::Node();
}

ParamReader& ParamReader::child(const std::string& key) {
  used_.insert(key);
  for (auto& c : children_) {
    if (c->first == key) return c->second;
  }
  YAML::Node n = has(key) ? node_[key] : YAML::Node();
  children_.push_back(std::make_unique<std::pair<std::string, ParamReader>>(
      key, ParamReader(n, source_, keyPath(key))));
  return children_.back()->second;
}

std::vector<ParamReader*> ParamReader::list(const std::string& key) {
  used_.insert(key);
  std::vector<ParamReader*> out;
  if (!has(key)) return out;
  const YAML::Node n = node_[key];
  if (!n.IsSequence()) fail(key, "must be a list");
  for (std::size_t i = 0; i < n.size(); ++i) {
    const std::string name = key + "[" + std::to_string(i) + "]";
    children_.push_back(std::make_unique<std::pair<std::string, ParamReader>>(
        name, ParamReader(n[i], source_, keyPath(name))));
    out.push_back(&children_.back()->second);
  }
  return out;
}

std::string ParamReader::scalarText(const std::string& key) const {
  const YAML::Node n = node_[key];
  if (!n.IsScalar()) fail(key, "must be a single value, got a list or mapping");
  return n.Scalar();
}

void ParamReader::read(const std::string& key, double& value, double min, double max) {
  used_.insert(key);
  if (!has(key)) return;
  const std::string text = scalarText(key);
  double v = 0.0;
  try {
    v = node_[key].as<double>();
  } catch (const YAML::Exception&) {
    fail(key, "must be a number, got '" + text + "'");
  }
  if (!std::isfinite(v) || v < min || v > max) {
    std::ostringstream os;
    os << "must be in [" << min << ", " << max << "], got '" << text << "'";
    fail(key, os.str());
  }
  value = v;
}

void ParamReader::read(const std::string& key, int& value, int min, int max) {
  used_.insert(key);
  if (!has(key)) return;
  const std::string text = scalarText(key);
  long long v = 0;
  try {
    v = node_[key].as<long long>();
  } catch (const YAML::Exception&) {
    fail(key, "must be an integer, got '" + text + "'");
  }
  if (v < min || v > max) {
    std::ostringstream os;
    os << "must be an integer in [" << min << ", " << max << "], got '" << text << "'";
    fail(key, os.str());
  }
  value = static_cast<int>(v);
}

void ParamReader::read(const std::string& key, bool& value) {
  used_.insert(key);
  if (!has(key)) return;
  const std::string text = scalarText(key);
  try {
    value = node_[key].as<bool>();
  } catch (const YAML::Exception&) {
    fail(key, "must be true or false, got '" + text + "'");
  }
}

void ParamReader::read(const std::string& key, std::string& value) {
  used_.insert(key);
  if (!has(key)) return;
  value = scalarText(key);
}

void ParamReader::read(const std::string& key, std::vector<double>& value) {
  used_.insert(key);
  if (!has(key)) return;
  const YAML::Node n = node_[key];
  if (!n.IsSequence()) fail(key, "must be a list of numbers");
  std::vector<double> out;
  for (std::size_t i = 0; i < n.size(); ++i) {
    try {
      out.push_back(n[i].as<double>());
    } catch (const YAML::Exception&) {
      fail(key, "element " + std::to_string(i) + " must be a number, got '" +
                    (n[i].IsScalar() ? n[i].Scalar() : std::string("a list or mapping")) + "'");
    }
    if (!std::isfinite(out.back())) fail(key, "element " + std::to_string(i) + " is not finite");
  }
  value = std::move(out);
}

void ParamReader::finish() const {
  if (node_ && node_.IsMap()) {
    for (const auto& kv : node_) {
      // YAML allows a list or a mapping as a key ("? [a, b]"); no parameter has one.
      if (!kv.first.IsScalar()) {
        throw ParamError(source_ + ": " +
                         (path_.empty() ? std::string("document") : "key '" + path_ + "'") +
                         " has a key that is a list or mapping, not a parameter name");
      }
      const std::string key = kv.first.Scalar();
      if (!used_.count(key)) fail(key, "is not a known parameter (misspelt?)");
    }
  }
  for (const auto& c : children_) c->second.finish();
}

}  // namespace tether::common
