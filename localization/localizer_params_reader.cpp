#include "localization/localizer_params_reader.h"

#include <charconv>
#include <sstream>
#include <stdexcept>
#include <string>

#include "common/param_reader.h"

namespace tether::localization {
namespace {

// Reads every field the file sets (types and keys; the ranges are validate()'s, some relate
// two fields). Files written before the stages were nested set the stages' fields at the top
// level (`min_inliers: 5` for `acceptance: {min_inliers: 5}`): `flat` is that top level, read
// too, and a field set both ways is an error.
class Reader {
 public:
  explicit Reader(common::ParamReader* r, common::ParamReader* flat = nullptr)
      : r_(r), flat_(flat) {}
  template <class T>
  void operator()(const char* key, T& value, const ParamRange&, const char*) {
    if (flat_ && flat_->has(key)) {
      if (r_->has(key)) flat_->fail(key, "is set twice: here and as " + r_->keyPath(key));
      flat_->read(key, value);
      return;
    }
    r_->read(key, value);
  }
  template <class Params>
  void group(const char* key, Params& params) {
    // The matcher was always nested: its keys never stood at the top level.
    const bool stage = flat_ == nullptr && std::string(key) != "matcher";
    Reader child(&r_->child(key), stage ? r_ : nullptr);
    params.visit(child);
  }

 private:
  common::ParamReader* r_;
  common::ParamReader* flat_;
};

// Writes every field as YAML, each after a comment with its doc and range.
class Writer {
 public:
  explicit Writer(std::ostream* out, std::string indent = "") : out_(out), indent_(indent) {}
  void operator()(const char* key, double value, const ParamRange& range, const char* doc) {
    // The shortest text that reads back as the same double.
    char text[32];
    const auto end = std::to_chars(text, text + sizeof text, value).ptr;
    line(key, std::string(text, end), doc, range.expected());
  }
  void operator()(const char* key, int value, const ParamRange& range, const char* doc) {
    line(key, std::to_string(value), doc, range.expected());
  }
  void operator()(const char* key, bool value, const ParamRange&, const char* doc) {
    line(key, value ? "true" : "false", doc, "true or false");
  }
  template <class Params>
  void group(const char* key, const Params& params) {
    *out_ << indent_ << key << ":\n";
    Writer child(out_, indent_ + "  ");
    params.visit(child);
  }

 private:
  void line(const char* key, const std::string& value, const char* doc, const std::string& range) {
    *out_ << indent_ << "# " << doc << " [" << range << "]\n"
          << indent_ << key << ": " << value << "\n";
  }
  std::ostream* out_;
  std::string indent_;
};

}  // namespace

LocalizerParams readLocalizerParams(const std::string& file, const LocalizerParams& defaults) {
  LocalizerParams p = defaults;
  common::ParamReader r = common::ParamReader::fromFile(file);
  Reader reader(&r);
  p.visit(reader);
  r.finish();
  try {
    p.validate();
  } catch (const std::invalid_argument& e) {
    throw common::ParamError(file + ": " + e.what());
  }
  return p;
}

std::string localizerParamsYaml(const LocalizerParams& params) {
  std::ostringstream out;
  Writer writer(&out);
  params.visit(writer);
  return out.str();
}

}  // namespace tether::localization
