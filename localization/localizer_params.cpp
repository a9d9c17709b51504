#include "localization/localizer_params.h"

#include <sstream>
#include <stdexcept>
#include <string>

namespace tether::localization {
namespace {

std::string number(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

// Checks every field against its range; the first outside it throws, naming the stage, the field
// and the value.
class Validator {
 public:
  explicit Validator(const char* group) : group_(group) {}

  void operator()(const char* key, double value, const ParamRange& range, const char*) const {
    if (!range.contains(value)) fail(key, std::to_string(value), range);
  }
  void operator()(const char* key, int value, const ParamRange& range, const char*) const {
    if (!range.contains(value)) fail(key, std::to_string(value), range);
  }
  void operator()(const char*, bool, const ParamRange&, const char*) const {}
  template <class Params>
  void group(const char*, const Params& params) const {
    params.validate();
  }

 private:
  [[noreturn]] void fail(const char* key, const std::string& value, const ParamRange& range) const {
    throw std::invalid_argument(std::string("localizer parameter ") + group_ + "." + key + " = " +
                                value + ": expected " + range.expected());
  }
  const char* group_;
};

}  // namespace

std::string ParamRange::expected() const {
  const bool has_lo = std::isfinite(lo), has_hi = std::isfinite(hi);
  const std::string low = *lo_name ? std::string(lo_name) : number(lo);
  std::string text;
  if (has_lo && has_hi) {
    text = low + (lo_open ? " < " : " <= ") + "value" + (hi_open ? " < " : " <= ") + number(hi);
  } else if (has_lo) {
    text = std::string(lo_open ? "> " : ">= ") + low;
  } else if (has_hi) {
    text = std::string(hi_open ? "< " : "<= ") + number(hi);
  } else {
    text = "a finite number";
  }
  if (*note) text += std::string(" (") + note + ")";
  return text;
}

void MatcherParams::validate() const { visit(Validator("matcher")); }
void LikelihoodParams::validate() const { visit(Validator("likelihood")); }
void CandidateParams::validate() const { visit(Validator("candidates")); }
void OptimiserParams::validate() const { visit(Validator("optimiser")); }
void VerificationParams::validate() const { visit(Validator("verification")); }
void RefinerParams::validate() const { visit(Validator("refiners")); }
void AcceptanceParams::validate() const { visit(Validator("acceptance")); }
void LocalizerParams::validate() const { visit(Validator("")); }

}  // namespace tether::localization
