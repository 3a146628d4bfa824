#pragma once
// What every fhdrl app shares, so that each app's main() is wiring only: the exit-code rule, one
// way of reporting errors, and where the shipped maps, weights and configs are found.
#include <CLI/CLI.hpp>

#include <cstdint>
#include <functional>
#include <string>

namespace fhdrl::app {

/// The one exit-status rule of every fhdrl app.
enum ExitCode : int {
  kExitOk = 0,             ///< done; for trials: every trial completed
  kExitBadInput = 1,       ///< a bad option, file or parameter: fhdrl::Error or a command-line error
  kExitTrialsFailed = 2,   ///< it ran, but some trial did not complete
  kExitInternalError = 3,  ///< anything else: a bug, or a resource the machine does not have
};

/// The paragraph on exit statuses that ends every app's --help.
std::string exit_codes_help();

/// Ends `app`'s --help with exit_codes_help() (after the footer the app set, if any), parses the command line into `app`, then runs
/// `body` and returns its exit status. --help prints
/// and returns 0; a command-line error or an fhdrl::Error prints "NAME: error: ..." and returns
/// kExitBadInput; any other exception prints "NAME: internal error: ..." and returns
/// kExitInternalError. NAME is app.get_name().
int run(CLI::App& app, int argc, char** argv, const std::function<int()>& body);

/// Adds `--NAME` reading a seed: decimal digits only, 0 to 2^64 − 1. A sign, a fraction, an empty
/// value or one past 2^64 − 1 is a command-line error naming the option (CLI11 alone would wrap
/// -1 round to 2^64 − 1, clamp 2^64 and read "" as 0).
CLI::Option* add_seed_option(CLI::App& app, const std::string& name, std::uint64_t& seed, const std::string& help);

/// Creates the missing folders above the output file `path` (given with `option`), as --out does
/// for a folder; FileError naming the path and the option when they cannot be made. Call it just
/// before writing, so that a run that fails first leaves no empty folder.
void create_parent_folders(const std::string& path, const std::string& option);

/// The shipped TD3 actor (weights/td3_actor.safetensors), looked up in this order: the folder beside
/// $FHDRL_DATA_DIR, the source tree the app was built from, the installed share/fhdrl/weights/.
/// FileError listing every place tried when none exists.
std::string shipped_weights();

/// A shipped map by file name ("scenario2.yaml"): $FHDRL_DATA_DIR/maps, the source tree's
/// data/maps, the installed share/fhdrl/maps. FileError listing every place tried.
std::string shipped_map(const std::string& file_name);

/// The shipped maps folder as shipped_map() finds it, for --help texts (never throws).
std::string shipped_maps_dir();

}  // namespace fhdrl::app
