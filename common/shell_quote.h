#pragma once
// Quoting for a POSIX shell command line (popen, std::system): any text as one word.

#include <string>

namespace tether::common {

// s in single quotes, each ' inside written as '\'' (close, escaped quote, reopen).
std::string shellQuote(const std::string& s);

}  // namespace tether::common
