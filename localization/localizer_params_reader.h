#pragma once
// LocalizerParams from and to YAML (common/param_reader.h: unknown keys and wrong types are
// errors naming the file and key; a value LocalizerParams::validate refuses is one naming the
// file, the field and the value). The keys are the struct's fields as listed by their visit()
// (localizer_params.h), the matcher's nested:
//   matcher: {min_correlation: 0.8}
//   min_log_likelihood_ratio: 15
// A file sets only what it names; every other field keeps its default.

#include <string>

#include "localization/localizer_params.h"

namespace tether::landmarks {

// Starts from `defaults` and overrides what the file sets.
LocalizerParams readLocalizerParams(const std::string& file, const LocalizerParams& defaults = {});

// Every field of `params` as YAML that readLocalizerParams reads back the same, each after a
// comment with its doc and range.
std::string localizerParamsYaml(const LocalizerParams& params);

}  // namespace tether::landmarks
