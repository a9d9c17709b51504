#include "common/number_list.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace tether::common {

std::vector<double> parseNumberList(const std::string& text, std::size_t n,
                                    const std::string& option) {
  std::vector<double> v;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) {
    try {
      std::size_t used = 0;
      v.push_back(std::stod(item, &used));
      if (used != item.size()) throw std::invalid_argument(item);
    } catch (const std::exception&) {
      throw std::invalid_argument(option + " '" + text + "': '" + item + "' is not a number");
    }
    if (!std::isfinite(v.back()))
      throw std::invalid_argument(option + " '" + text + "': not finite");
  }
  if (v.size() != n) {
    throw std::invalid_argument(option + " '" + text + "': expected " + std::to_string(n) +
                                " comma-separated numbers");
  }
  return v;
}

}  // namespace tether::common
