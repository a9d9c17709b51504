#pragma once
// LocalizerParams from and to YAML (common/param_reader.h: unknown keys and wrong types are
// errors naming the file and key; a value LocalizerParams::validate refuses is one naming the
// file, the field and the value). One mapping per stage, its keys the stage's fields as listed
// by their fields() (localizer_params.h):
//   matcher: {min_correlation: 0.8}
//   acceptance: {min_log_likelihood_ratio: 15}
// A file sets only what it names; every other field keeps its default. Files of the flat layout
// before the stages (`min_log_likelihood_ratio: 15` at the top level) still read the same.

#include <string>

#include "localization/localizer_params.h"

namespace tether::localization {

// Starts from `defaults` and overrides what the file sets.
LocalizerParams readLocalizerParams(const std::string& file, const LocalizerParams& defaults = {});

// Every field of `params` as YAML that readLocalizerParams reads back the same, each after a
// comment with its doc and range.
std::string localizerParamsYaml(const LocalizerParams& params);

}  // namespace tether::localization
