#pragma once
/// What decides a run's outcomes besides (map, method, seed), kept in DIR/settings.txt, so that a
/// resume into the same directory never mixes results of two settings.
#include <string>

namespace fhdrl {

/// The settings text fhdrl_bench records: one JSON line with the config file (may be empty) and
/// its FNV-1a hash, the time limit (simulated seconds), and the TD3 weights (may be empty) and their
/// hash (empty when the file does not exist). Throws FileError when the config cannot be read.
std::string run_settings_text(const std::string& config_path, double time_limit_s, const std::string& weights);

/// FNV-1a 64 of the bytes as 16 lowercase hex digits.
std::string fnv1a_hex(const std::string& bytes);

/// Records `settings` in DIR/settings.txt when there is none; throws ParameterError (field "--out")
/// quoting both when the recorded settings differ. Empty `settings`: no check.
void check_run_settings(const std::string& out_dir, const std::string& settings);

}  // namespace fhdrl
