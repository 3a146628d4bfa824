#pragma once
/// Whole-file writes that never leave a half-written file behind: the bytes go to a temporary
/// file in the target's directory, which is then renamed over the target (rename(2) is atomic
/// within one file system, so readers see either the old file or the complete new one).
#include <string>

namespace fhdrl {

/// Replaces the file at `path` with `bytes`; throws FileError naming the path when the directory
/// is missing or not writable. No fsync: atomic against crashes of this process, not power loss.
void write_file_atomically(const std::string& path, const std::string& bytes);

/// Reads a whole file as bytes; throws FileError naming the path when it cannot be opened or read.
std::string read_file(const std::string& path);

}  // namespace fhdrl
