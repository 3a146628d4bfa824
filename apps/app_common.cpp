#include "app_common.hpp"

#include <fhdrl/core/error.hpp>
#include <fhdrl/core/text.hpp>

#include <cerrno>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <vector>

namespace fhdrl::app {
namespace {

// The data folders to look in, most specific first. The source tree keeps data/ and weights/ side
// by side; an install puts data/'s contents, weights/ and configs/ under share/fhdrl/.
struct DataRoot {
  std::filesystem::path data;     // holds maps/
  std::filesystem::path weights;  // holds td3_actor.safetensors
};

std::vector<DataRoot> data_roots() {
  std::vector<DataRoot> roots;
  if (const char* env = std::getenv("FHDRL_DATA_DIR"); env && *env)
    roots.push_back({env, std::filesystem::path(env) / ".." / "weights"});
  roots.push_back({FHDRL_DATA_DIR, std::filesystem::path(FHDRL_DATA_DIR) / ".." / "weights"});
  roots.push_back({FHDRL_INSTALLED_DATA_DIR, std::filesystem::path(FHDRL_INSTALLED_DATA_DIR) / "weights"});
  return roots;
}

std::string first_existing(const std::vector<std::filesystem::path>& candidates, const std::string& what) {
  std::vector<std::string> tried;
  for (const auto& c : candidates) {
    const std::string path = c.lexically_normal().string();
    if (std::filesystem::is_regular_file(path)) return path;
    tried.push_back(path);
  }
  throw FileError(tried.back(), "no " + what + " found (tried " + join(tried, ", ") +
                                    "); name the file explicitly or set FHDRL_DATA_DIR to a data/ folder");
}

}  // namespace

std::string exit_codes_help() {
  return "Exit status: 0 done (every trial completed), 1 bad input (an option, file or parameter; the\n"
         "message names it), 2 it ran but some trial did not complete, 3 internal error.";
}

int run(CLI::App& app, int argc, char** argv, const std::function<int()>& body) {
  const std::string name = app.get_name();
  // Kept after a footer of the app's own (its examples), added once.
  const std::string footer = app.get_footer();
  if (footer.find(exit_codes_help()) == std::string::npos)
    app.footer(footer.empty() ? "\n" + exit_codes_help() : footer + "\n" + exit_codes_help());
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::cerr << name << ": error: " << e.what() << "\n"
              << "Run with --help for more information.\n";
    return kExitBadInput;
  }
  try {
    return body();
  } catch (const Error& e) {
    std::cerr << name << ": error: " << e.what() << "\n";
    return kExitBadInput;
  } catch (const std::exception& e) {
    std::cerr << name << ": internal error: " << e.what() << "\n";
    return kExitInternalError;
  }
}

CLI::Option* add_seed_option(CLI::App& app, const std::string& name, std::uint64_t& seed, const std::string& help) {
  const std::string flag = name;
  return app
      .add_option_function<std::string>(
          name,
          [&seed, flag](const std::string& text) {
            const bool digits = !text.empty() && text.size() <= 20 &&
                                text.find_first_not_of("0123456789") == std::string::npos;
            errno = 0;
            const unsigned long long value = digits ? std::strtoull(text.c_str(), nullptr, 10) : 0;
            if (!digits || errno == ERANGE)
              throw CLI::ValidationError(flag, "must be a whole number from 0 to 18446744073709551615, got '" + text + "'");
            seed = value;
          },
          help + " [default " + std::to_string(seed) + "]")
      ->type_name("UINT");
}

void create_parent_folders(const std::string& path, const std::string& option) {
  const std::filesystem::path parent = std::filesystem::path(path).parent_path();
  if (parent.empty()) return;
  std::error_code ec;
  std::filesystem::create_directories(parent, ec);
  if (ec || !std::filesystem::is_directory(parent))
    throw FileError(path, "cannot create the folder " + parent.string() + " for " + option +
                              (ec ? ": " + ec.message() : std::string()));
}

std::string shipped_weights() {
  std::vector<std::filesystem::path> candidates;
  for (const DataRoot& root : data_roots()) candidates.push_back(root.weights / "td3_actor.safetensors");
  return first_existing(candidates, "shipped TD3 actor");
}

std::string shipped_map(const std::string& file_name) {
  std::vector<std::filesystem::path> candidates;
  for (const DataRoot& root : data_roots()) candidates.push_back(root.data / "maps" / file_name);
  return first_existing(candidates, "shipped map " + file_name);
}

std::string shipped_maps_dir() {
  for (const DataRoot& root : data_roots())
    if (std::filesystem::is_directory(root.data / "maps")) return (root.data / "maps").lexically_normal().string();
  return (std::filesystem::path(FHDRL_DATA_DIR) / "maps").lexically_normal().string();
}

}  // namespace fhdrl::app
