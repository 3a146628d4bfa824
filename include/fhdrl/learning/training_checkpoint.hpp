#pragma once
/// Training checkpoints that a kill at any moment leaves whole: the previous checkpoint or the new
/// one, never a mix.
///
/// How: the whole checkpoint (Td3::save_checkpoint's files plus trainer.json) is written into a
/// sibling folder `<dir>.tmp-<pid>`; then the old `<dir>` is renamed to `<dir>.old`, the new folder
/// is renamed to `<dir>`, and `<dir>.old` is removed. rename(2) of a folder is atomic within one file
/// system, so at every moment `<dir>` or (between the two renames) `<dir>.old` holds a complete
/// checkpoint; resolve_checkpoint_dir() picks `<dir>.old` when `<dir>` is missing. A leftover
/// `<dir>.tmp-*` is an unfinished write: never read, removed by the next save. No fsync: whole
/// against a killed process, not against power loss.
#include <fhdrl/learning/td3.hpp>

#include <cstdint>
#include <functional>
#include <string>

namespace fhdrl {

/// The trainer's own counters stored beside the learner (trainer.json).
struct TrainerState {
  std::int64_t step = 0;       ///< environment steps taken
  std::int64_t episode = 0;    ///< episodes finished
  double best_success = -1.0;  ///< best selection score of the in-training evaluations so far
};

/// Called with each checkpoint file's path once it is written, and with "<dir>.old" once the old
/// checkpoint is renamed away (before the new one is renamed into place). For fault injection.
using CheckpointHook = std::function<void(const std::string& path)>;

/// Writes td3 and state as the checkpoint folder `dir`, replacing a previous one atomically (see
/// above). Throws FileError when a file or folder cannot be written or renamed.
void save_training_checkpoint(const std::string& dir, const Td3& td3, const TrainerState& state,
                              const CheckpointHook& hook = nullptr);

/// The folder to resume from for the checkpoint `dir`: `dir` itself, or `<dir>.old` when a save was
/// killed between its two renames. FileError when neither exists.
std::string resolve_checkpoint_dir(const std::string& dir);

/// Restores td3 from the checkpoint `dir` (resolved as above) and returns the trainer state.
/// FileError / FormatError for a missing or malformed checkpoint.
TrainerState load_training_checkpoint(const std::string& dir, Td3& td3);

}  // namespace fhdrl
