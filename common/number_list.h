#pragma once
// Parsing of comma-separated numbers given on a command line ("1.5,2,90").

#include <string>
#include <vector>

namespace tether::common {

// Exactly n finite numbers; throws std::invalid_argument naming `option`, the text and the
// offending item.
std::vector<double> parseNumberList(const std::string& text, std::size_t n,
                                    const std::string& option);

}  // namespace tether::common
