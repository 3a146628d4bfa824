#include <fhdrl/benchmark/run_settings.hpp>
#include <fhdrl/core/error.hpp>
#include <fhdrl/io/atomic_file.hpp>

#include <cctype>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <sstream>

namespace fhdrl {
namespace {

namespace fs = std::filesystem;

// A JSON string of a file path: quotes and backslashes escaped (settings.txt is compared as text,
// so its layout stays what earlier runs wrote).
std::string json_string(const std::string& s) {
  std::string out = "\"";
  for (const char c : s) {
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  return out + "\"";
}

std::string without_trailing_space(std::string s) {
  while (!s.empty() && std::isspace(static_cast<unsigned char>(s.back()))) s.pop_back();
  return s;
}

}  // namespace

std::string fnv1a_hex(const std::string& bytes) {
  std::uint64_t h = 0xcbf29ce484222325ull;
  for (const unsigned char c : bytes) h = (h ^ c) * 0x100000001b3ull;
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h));
  return buf;
}

std::string run_settings_text(const std::string& config_path, double time_limit_s, const std::string& weights) {
  const std::string config_hash = config_path.empty() ? "" : fnv1a_hex(read_file(config_path));
  const std::string weights_hash = weights.empty() || !fs::exists(weights) ? "" : fnv1a_hex(read_file(weights));
  std::ostringstream s;
  s << "{\"config\": " << json_string(config_path) << ", \"config_fnv1a\": " << json_string(config_hash)
    << ", \"time_limit_s\": " << time_limit_s << ", \"weights\": " << json_string(weights)
    << ", \"weights_fnv1a\": " << json_string(weights_hash) << "}\n";
  return s.str();
}

void check_run_settings(const std::string& out_dir, const std::string& settings) {
  if (settings.empty()) return;
  const std::string settings_path = out_dir + "/settings.txt";
  if (!fs::exists(settings_path)) {
    write_file_atomically(settings_path, settings);
    return;
  }
  const std::string recorded = read_file(settings_path);
  if (recorded != settings)
    throw ParameterError("--out", out_dir + " holds trials run with other settings (" + settings_path + ": " +
                                      without_trailing_space(recorded) + "; now: " + without_trailing_space(settings) +
                                      "); rerun with the same --config, --time-limit and --weights, or use another --out");
}

}  // namespace fhdrl
