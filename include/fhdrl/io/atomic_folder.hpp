#pragma once
/// A folder of files that appears as a set: the files are written into a hidden temporary folder
/// beside the target, which commit() renames into place. A run that fails (the AtomicFolder is
/// destroyed uncommitted) removes the temporary folder and leaves nothing at the target, not even
/// an empty folder or the target's missing parents; a killed run leaves only the hidden temporary
/// folder (`.NAME.tmp-*`), never a half-written target.
#include <string>

namespace fhdrl {

class AtomicFolder {
 public:
  /// Creates the temporary folder for `target` in the nearest folder on its path that exists (so
  /// that the final rename stays on one file system). Throws FileError naming `target` when that
  /// place is not writable, or when `target` exists and is not a folder.
  explicit AtomicFolder(std::string target);
  /// Removes the temporary folder and its contents unless commit() succeeded.
  ~AtomicFolder();
  AtomicFolder(const AtomicFolder&) = delete;
  AtomicFolder& operator=(const AtomicFolder&) = delete;

  /// Where the files go until commit(): the temporary folder.
  const std::string& path() const { return staging_; }
  /// path() + "/" + name.
  std::string file(const std::string& name) const { return staging_ + "/" + name; }
  /// The folder the files end up in.
  const std::string& target() const { return target_; }

  /// Moves the set into place: creates the target's missing parents and renames the temporary
  /// folder to the target (atomic when the target does not exist or is an empty folder). Into an
  /// existing non-empty folder each file is renamed over its namesake one by one (each file whole,
  /// the others the folder held are kept). Throws FileError naming the target; the temporary
  /// folder is then removed by the destructor. Calling it twice is a no-op.
  void commit();
  bool committed() const { return committed_; }

 private:
  std::string target_;
  std::string staging_;
  bool committed_ = false;
};

}  // namespace fhdrl
