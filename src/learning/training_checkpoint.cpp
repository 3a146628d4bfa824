#include <fhdrl/core/error.hpp>
#include <fhdrl/io/atomic_file.hpp>
#include <fhdrl/learning/training_checkpoint.hpp>

#include <nlohmann/json.hpp>

#include <filesystem>
#include <fstream>

#include <unistd.h>

namespace fhdrl {
namespace {

namespace fs = std::filesystem;
constexpr const char* kTrainerJson = "trainer.json";

// "out/a_checkpoint/" and "out/a_checkpoint" name the same folder; siblings hang off the latter.
std::string without_trailing_slash(const std::string& dir) {
  fs::path p = fs::path(dir).lexically_normal();
  if (p.filename().empty() && p.has_parent_path()) p = p.parent_path();
  return p.string();
}

void remove_folder(const std::string& dir) {
  std::error_code ec;
  fs::remove_all(dir, ec);
  if (ec) throw FileError(dir, "cannot remove: " + ec.message());
}

void rename_folder(const std::string& from, const std::string& to) {
  std::error_code ec;
  fs::rename(from, to, ec);
  if (ec) throw FileError(from, "cannot rename to " + to + ": " + ec.message());
}

// `<dir>.tmp-*` folders are saves that were killed before they were complete.
void remove_unfinished_writes(const std::string& dir) {
  const fs::path p(dir);
  const fs::path parent = p.has_parent_path() ? p.parent_path() : fs::path(".");
  const std::string prefix = p.filename().string() + ".tmp-";
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator(parent, ec))
    if (entry.path().filename().string().rfind(prefix, 0) == 0) remove_folder(entry.path().string());
}

}  // namespace

void save_training_checkpoint(const std::string& dir_arg, const Td3& td3, const TrainerState& state,
                              const CheckpointHook& hook) {
  const std::string dir = without_trailing_slash(dir_arg);
  const std::string tmp = dir + ".tmp-" + std::to_string(::getpid());
  const std::string old = dir + ".old";
  remove_unfinished_writes(dir);
  td3.save_checkpoint(tmp, hook);
  nlohmann::json j;
  j["step"] = state.step;
  j["episode"] = state.episode;
  j["best_success"] = state.best_success;
  const std::string trainer_path = (fs::path(tmp) / kTrainerJson).string();
  write_file_atomically(trainer_path, j.dump() + "\n");
  if (hook) hook(trainer_path);
  if (fs::exists(dir)) {
    remove_folder(old);  // a complete `dir` exists: the older copy is not needed
    rename_folder(dir, old);
    if (hook) hook(old);
  }
  rename_folder(tmp, dir);
  remove_folder(old);
}

std::string resolve_checkpoint_dir(const std::string& dir_arg) {
  const std::string dir = without_trailing_slash(dir_arg);
  if (fs::is_directory(dir)) return dir;
  if (fs::is_directory(dir + ".old")) return dir + ".old";
  throw FileError(dir, "no checkpoint folder (nor " + dir + ".old)");
}

TrainerState load_training_checkpoint(const std::string& dir_arg, Td3& td3) {
  const std::string dir = resolve_checkpoint_dir(dir_arg);
  td3.load_checkpoint(dir);
  const std::string state_path = (fs::path(dir) / kTrainerJson).string();
  std::ifstream f(state_path);
  if (!f) throw FileError(state_path, "missing trainer state of the checkpoint");
  TrainerState state;
  try {
    nlohmann::json j;
    f >> j;
    state.step = j.at("step").get<std::int64_t>();
    state.episode = j.at("episode").get<std::int64_t>();
    state.best_success = j.value("best_success", -1.0);
  } catch (const nlohmann::json::exception& e) {
    throw FormatError(state_path, e.what());
  }
  return state;
}

}  // namespace fhdrl
