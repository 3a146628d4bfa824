#include <fhdrl/core/error.hpp>
#include <fhdrl/io/atomic_folder.hpp>

#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <random>
#include <system_error>

#include <sys/stat.h>
#include <unistd.h>

namespace fhdrl {
namespace {

namespace fs = std::filesystem;

std::atomic<unsigned> g_counter{0};

// Absolute and without "." or ".." or a trailing '/', so that its parent is the folder it sits in.
fs::path resolved(const std::string& target) {
  fs::path t = fs::absolute(target).lexically_normal();
  if (t.filename().empty() && t != t.root_path()) t = t.parent_path();
  return t;
}

// The first folder on `target`'s path that exists, and the name of the component below it
// (the first one that is missing, or the target itself).
struct Anchor {
  fs::path folder;
  std::string name;
};

Anchor anchor_of(const fs::path& target) {
  fs::path missing = target;
  fs::path parent = target.parent_path();
  std::error_code ec;
  while (!parent.empty() && !fs::exists(parent, ec)) {
    missing = parent;
    parent = parent.parent_path();
  }
  return {parent.empty() ? fs::path(".") : parent, missing.filename().string()};
}

// mkdir with 0777 so the process umask applies, as for any folder the apps create (mkdtemp would
// make it 0700); a unique name from the pid, a counter and a random draw, retried on a clash.
std::string make_staging(const Anchor& anchor, const std::string& target) {
  std::random_device entropy;
  for (int attempt = 0; attempt < 100; ++attempt) {
    char suffix[64];
    std::snprintf(suffix, sizeof suffix, ".tmp-%ld-%u-%08x", static_cast<long>(::getpid()), g_counter++,
                  static_cast<unsigned>(entropy()));
    const fs::path staging = anchor.folder / ("." + anchor.name + suffix);
    if (::mkdir(staging.c_str(), 0777) == 0) return staging.string();
    if (errno != EEXIST)
      throw FileError(target, "cannot create a temporary folder in " + anchor.folder.string() + ": " +
                                  std::strerror(errno));
  }
  throw FileError(target, "cannot find a free temporary folder name in " + anchor.folder.string());
}

// Renames every entry of `from` over its namesake in `into`, descending into folders both hold.
void merge_into(const fs::path& from, const fs::path& into, const std::string& target) {
  for (const auto& entry : fs::directory_iterator(from)) {
    const fs::path dest = into / entry.path().filename();
    std::error_code ec;
    if (entry.is_directory() && fs::is_directory(dest, ec)) {
      merge_into(entry.path(), dest, target);
      continue;
    }
    if (std::rename(entry.path().c_str(), dest.c_str()) != 0)
      throw FileError(target, "cannot move " + entry.path().filename().string() + " into place: " +
                                  std::strerror(errno));
  }
}

}  // namespace

AtomicFolder::AtomicFolder(std::string target) : target_(std::move(target)) {
  if (target_.empty()) throw FileError(target_, "cannot write a folder with an empty path");
  const fs::path t = resolved(target_);
  if (t == t.root_path()) throw FileError(target_, "cannot write the outputs as the root folder");
  std::error_code ec;
  if (fs::exists(t, ec) && !fs::is_directory(t, ec)) throw FileError(target_, "exists and is not a folder");
  const Anchor anchor = anchor_of(t);
  if (!fs::is_directory(anchor.folder, ec))
    throw FileError(target_, anchor.folder.string() + " is not a folder, so no folder can be made under it");
  staging_ = make_staging(anchor, target_);
}

AtomicFolder::~AtomicFolder() {
  std::error_code ec;
  if (!staging_.empty()) fs::remove_all(staging_, ec);  // after commit() only what a merge left
}

void AtomicFolder::commit() {
  if (committed_) return;
  const fs::path t = resolved(target_);
  std::error_code ec;
  if (const fs::path parent = t.parent_path(); !parent.empty()) {
    fs::create_directories(parent, ec);
    if (ec) throw FileError(target_, "cannot create the folder " + parent.string() + ": " + ec.message());
  }
  // rename(2) replaces a missing or empty folder in one step.
  if (std::rename(staging_.c_str(), t.c_str()) == 0) {
    committed_ = true;
    staging_.clear();
    return;
  }
  const int err = errno;
  if (err != ENOTEMPTY && err != EEXIST) throw FileError(target_, std::string("cannot move into place: ") + std::strerror(err));
  if (!fs::is_directory(t, ec)) throw FileError(target_, "exists and is not a folder");
  merge_into(staging_, t, target_);
  committed_ = true;
}

}  // namespace fhdrl
