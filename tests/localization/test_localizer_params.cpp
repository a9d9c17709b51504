// Localizer parameters from YAML (localization/localizer_params_reader.h): what a file sets is
// used, the rest keeps its default, and a bad file is an error naming the file, key and value.
#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "common/param_reader.h"
#include "localization/localizer_params_reader.h"
#include "tests/localization/test_localization_fixture.h"

namespace fs = std::filesystem;
using namespace tether::landmarks;
using namespace tether::localization;
using tether::common::Pose2;

namespace {

std::string writeYaml(const std::string& name, const std::string& text) {
  const fs::path dir = fs::temp_directory_path() / "tether_localizer_params";
  fs::create_directories(dir);
  const std::string file = (dir / name).string();
  std::ofstream(file) << text;
  return file;
}

std::string errorOf(const std::string& file) {
  try {
    readLocalizerParams(file);
  } catch (const tether::common::ParamError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST_CASE("localizer parameters: a file overrides what it sets", "[localizer][params]") {
  const std::string file = writeYaml("some.yaml",
                                     "acceptance:\n"
                                     "  min_log_likelihood_ratio: 15\n"
                                     "  featureless_fraction: 0.05\n"
                                     "refiners: {twin_min_votes: 0, ridge_steps: 1}\n"
                                     "verification: {guided_matching: false}\n"
                                     "matcher: {min_correlation: 0.8}\n");
  const LocalizerParams d;
  const LocalizerParams p = readLocalizerParams(file);
  CHECK(p.acceptance.min_log_likelihood_ratio == 15.0);
  CHECK(p.refiners.twin_min_votes == 0);
  CHECK_FALSE(p.verification.guided_matching);
  CHECK(p.matcher.min_correlation == 0.8);
  CHECK(p.acceptance.featureless_fraction == 0.05);
  CHECK(p.refiners.ridge_steps == 1);
  // Everything else: the defaults given.
  CHECK(p.acceptance.min_found_fraction == d.acceptance.min_found_fraction);
  CHECK(p.acceptance.ambiguity_margin == d.acceptance.ambiguity_margin);
  CHECK(p.matcher.min_margin == d.matcher.min_margin);
  LocalizerParams other;
  other.acceptance.min_found_fraction = 0.5;
  CHECK(readLocalizerParams(file, other).acceptance.min_found_fraction == 0.5);
  // An empty file: the defaults.
  CHECK(readLocalizerParams(writeYaml("empty.yaml", "")).optimiser.starts == d.optimiser.starts);
}

TEST_CASE("localizer parameters: a flat file of the layout before the stages reads the same",
          "[localizer][params]") {
  const LocalizerParams flat = readLocalizerParams(writeYaml("flat.yaml",
                                                             "min_log_likelihood_ratio: 15\n"
                                                             "twin_min_votes: 0\n"
                                                             "guided_matching: false\n"
                                                             "matcher: {min_correlation: 0.8}\n"));
  CHECK(flat.acceptance.min_log_likelihood_ratio == 15.0);
  CHECK(flat.refiners.twin_min_votes == 0);
  CHECK_FALSE(flat.verification.guided_matching);
  CHECK(flat.matcher.min_correlation == 0.8);
  CHECK(flat.optimiser.starts == LocalizerParams{}.optimiser.starts);
  // Set both ways, a field is an error naming both places.
  const std::string twice = writeYaml("twice.yaml", "starts: 4\noptimiser: {starts: 6}\n");
  const std::string e = errorOf(twice);
  CHECK(e.find("'starts'") != std::string::npos);
  CHECK(e.find("optimiser.starts") != std::string::npos);
  // The matcher was always nested: its fields at the top level are unknown keys.
  CHECK(errorOf(writeYaml("matcher_flat.yaml", "min_correlation: 0.8\n")).find("min_correlation") !=
        std::string::npos);
}

TEST_CASE("localizer parameters: a bad file names the file, the key and the value",
          "[localizer][params]") {
  struct Case {
    const char* file;
    const char* yaml;
    std::vector<std::string> said;  // besides the file's name
  };
  const std::vector<Case> cases{
      {"typo.yaml", "min_log_likelihood: 15\n", {"min_log_likelihood"}},
      {"nested.yaml", "matcher: {min_corelation: 0.8}\n", {"matcher.min_corelation"}},
      {"stage.yaml", "acceptance: {min_inlier: 3}\n", {"acceptance.min_inlier"}},
      {"nested_range.yaml",
       "acceptance: {min_found_fraction: 2}\n",
       {"acceptance.min_found_fraction", "2"}},
      {"range.yaml", "min_found_fraction: 1.5\n", {"min_found_fraction", "1.5"}},
      {"texture.yaml", "featureless_fraction: -0.1\n", {"featureless_fraction", "-0.1"}},
      {"ridge.yaml", "ridge_step_m: 0\n", {"ridge_step_m", "0"}},
      // Two fields together: the false detection rate must stay under the detection rate.
      {"pair.yaml", "guided_false_detection: 0.96\n", {"guided_false_detection"}},
      {"type.yaml", "starts: many\n", {"starts", "many"}}};
  for (const Case& c : cases) {
    const std::string file = writeYaml(c.file, c.yaml);
    const std::string e = errorOf(file);
    INFO(c.yaml << " -> " << e);
    CHECK(e.find(file) != std::string::npos);
    for (const auto& word : c.said) CHECK(e.find(word) != std::string::npos);
  }

  CHECK_THROWS(readLocalizerParams(
      (fs::temp_directory_path() / "tether_localizer_params" / "none.yaml").string()));
}

TEST_CASE("localizer parameters from a file change what the localizer accepts",
          "[localizer][params]") {
  const auto& f = tether::testing::labMap();
  std::mt19937_64 rng(3);
  const Pose2 truth(2.0, 2.0, f.theta);
  const cv::Mat image = tether::testing::renderAt(f.world, truth, &rng);
  const LocalizationResult by_default = f.localizer->localize(image);
  INFO("default: ratio " << by_default.log_likelihood_ratio << ", " << by_default.reason);
  REQUIRE(by_default.accepted);
  REQUIRE(by_default.passes_except_ratio);

  // A threshold above this view's ratio rejects it, for that reason alone, at the same pose.
  const double above = by_default.log_likelihood_ratio + 1.0;
  const MapLocalizer strict(
      f.map, readLocalizerParams(writeYaml(
                 "strict.yaml", "min_log_likelihood_ratio: " + std::to_string(above) + "\n")));
  const LocalizationResult r = strict.localize(image);
  INFO("strict: " << r.reason);
  CHECK_FALSE(r.accepted);
  CHECK(r.passes_except_ratio);
  CHECK(r.reason.find("log-likelihood ratio") != std::string::npos);
  CHECK(std::abs(r.pose.x - by_default.pose.x) < 1e-6);
  CHECK(std::abs(r.pose.y - by_default.pose.y) < 1e-6);
}

namespace {

// Every field as "key=value" text, in the order visit() lists them.
struct FieldText {
  std::vector<std::string> fields;
  std::string prefix;
  template <class T>
  void operator()(const char* key, const T& value, const ParamRange&, const char*) {
    std::ostringstream s;
    s.precision(17);
    s << prefix << key << "=" << value;
    fields.push_back(s.str());
  }
  template <class Params>
  void group(const char* key, const Params& params) {
    FieldText child{{}, prefix + key + "."};
    params.visit(child);
    fields.insert(fields.end(), child.fields.begin(), child.fields.end());
  }
};

std::vector<std::string> fieldsOf(const LocalizerParams& p) {
  FieldText t;
  p.visit(t);
  return t.fields;
}

}  // namespace

TEST_CASE("localizer parameters: what the writer writes reads back the same",
          "[localizer][params]") {
  LocalizerParams p;
  p.likelihood.outlier_fraction = 0.123456789;
  p.refiners.twin_min_votes = 0;
  p.verification.guided_matching = false;
  p.matcher.min_correlation = 0.8;
  p.acceptance.min_log_likelihood_ratio = -3.5;
  const std::string yaml = localizerParamsYaml(p);
  // Every key once, each after its doc and range.
  CHECK(yaml.find("outlier_fraction: 0.123456789\n") != std::string::npos);
  CHECK(yaml.find("matcher:\n") != std::string::npos);
  CHECK(yaml.find("  min_correlation: 0.8\n") != std::string::npos);
  CHECK(yaml.find("acceptance:\n") != std::string::npos);
  CHECK(yaml.find("[0 <= value <= 1]\n  min_found_fraction: 0.8\n") != std::string::npos);
  const LocalizerParams back = readLocalizerParams(writeYaml("written.yaml", yaml));
  const auto want = fieldsOf(p), got = fieldsOf(back);
  CHECK(want.size() == 54);
  CHECK(got == want);
  // The defaults' file is the defaults.
  CHECK(fieldsOf(readLocalizerParams(
            writeYaml("defaults.yaml", localizerParamsYaml(LocalizerParams{})))) ==
        fieldsOf(LocalizerParams{}));
}
