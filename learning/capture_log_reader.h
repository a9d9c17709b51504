#pragma once
// Reads the CAPTURE events of an LCM log file (lcm::LogFile) into a training set. Part of the
// tether-learn program, not of the library (which knows nothing of LCM). Events that do not
// decode are counted and skipped, never fatal.

#include <string>

#include "learning/training_set.h"

namespace tether::learning {

struct CaptureLogStats {
  int events = 0;  // CAPTURE events seen
  int bad = 0;     // skipped: undecodable message or image, or non-finite pose
  std::string first_error;
};

// The images come in time order (capture utime), whatever their order in the file.
// `channel` is the full channel name (prefix included). Throws TrainingSetError if the log cannot
// be opened or holds no usable capture.
TrainingSet loadCaptureLog(const std::string& file, const std::string& channel,
                           CaptureLogStats* stats, const LoadProgress& progress = {});

}  // namespace tether::learning
