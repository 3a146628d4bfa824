#include <fhdrl/core/text.hpp>

#include <cstdio>
#include <sstream>

namespace fhdrl {

std::string format_fixed(double value, int decimals) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, value);
  return buf;
}

std::string format_general(double value, int significant) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*g", significant, value);
  return buf;
}

std::string join(const std::vector<std::string>& items, const std::string& separator) {
  std::string out;
  for (std::size_t i = 0; i < items.size(); ++i) {
    if (i > 0) out += separator;
    out += items[i];
  }
  return out;
}

std::vector<std::string> split(const std::string& text, char separator) {
  std::vector<std::string> parts;
  std::istringstream in(text);
  for (std::string part; std::getline(in, part, separator);) parts.push_back(part);
  return parts;
}

std::vector<std::string> split_nonempty(const std::string& text, char separator) {
  std::vector<std::string> parts;
  for (std::string& part : split(text, separator))
    if (!part.empty()) parts.push_back(std::move(part));
  return parts;
}

}  // namespace fhdrl
