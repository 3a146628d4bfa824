#include <fhdrl/core/error.hpp>
#include <fhdrl/io/atomic_file.hpp>
#include <fhdrl/io/atomic_folder.hpp>

#include <gtest/gtest.h>

#include <algorithm>
#include <csignal>
#include <filesystem>
#include <string>
#include <vector>

#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include "scratch_dir.hpp"

namespace fhdrl {
namespace {

namespace fs = std::filesystem;

fs::path fresh_dir() { return test::fresh_dir("fhdrl_folder"); }

std::vector<std::string> names(const fs::path& dir) { return test::entry_names(dir); }

TEST(AtomicFolder, FilesAppearOnlyAtCommitAndTogether) {
  const fs::path dir = fresh_dir();
  const std::string target = (dir / "trial").string();
  {
    AtomicFolder folder(target);
    EXPECT_EQ(folder.target(), target);
    EXPECT_EQ(fs::path(folder.path()).parent_path(), dir);
    EXPECT_EQ(fs::path(folder.path()).filename().string().rfind(".trial.tmp-", 0), 0u) << folder.path();
    write_file_atomically(folder.file("summary.json"), "{}");
    write_file_atomically(folder.file("timeline.csv"), "t\n");
    EXPECT_FALSE(fs::exists(target)) << "visible before commit";
    folder.commit();
    EXPECT_TRUE(folder.committed());
    folder.commit();  // a no-op
  }
  EXPECT_EQ(names(dir), (std::vector<std::string>{"trial"}));  // no temporary left beside it
  EXPECT_EQ(names(target), (std::vector<std::string>{"summary.json", "timeline.csv"}));
  EXPECT_EQ(read_file(target + "/summary.json"), "{}");
  struct stat st {};
  ASSERT_EQ(::stat(target.c_str(), &st), 0);
  EXPECT_NE(st.st_mode & 0055, 0u) << "the folder has the umask's mode, not mkdtemp's 0700";
  fs::remove_all(dir);
}

TEST(AtomicFolder, AFailedRunLeavesNothingNotEvenTheMissingParents) {
  const fs::path dir = fresh_dir();
  const std::string target = (dir / "a" / "b" / "trial").string();
  {
    AtomicFolder folder(target);
    EXPECT_EQ(fs::path(folder.path()).parent_path(), dir) << "staged in the nearest existing folder";
    write_file_atomically(folder.file("summary.json"), "{}");
    EXPECT_FALSE(fs::exists(dir / "a"));
  }  // destroyed uncommitted: the run failed
  EXPECT_TRUE(names(dir).empty());
  {
    AtomicFolder folder(target);
    write_file_atomically(folder.file("x"), "1");
    folder.commit();
  }
  EXPECT_EQ(read_file(target + "/x"), "1");
  EXPECT_EQ(names(dir), (std::vector<std::string>{"a"}));
  fs::remove_all(dir);
}

TEST(AtomicFolder, ReplacesAnEmptyFolderAndMergesIntoAFullOne) {
  const fs::path dir = fresh_dir();
  const std::string target = (dir / "out").string();
  fs::create_directories(target);
  {
    AtomicFolder folder(target);
    write_file_atomically(folder.file("summary.json"), "first");
    folder.commit();
  }
  EXPECT_EQ(read_file(target + "/summary.json"), "first");
  write_file_atomically(target + "/notes.txt", "the user's");
  fs::create_directories(target + "/sub");
  write_file_atomically(target + "/sub/old", "o");
  {
    AtomicFolder folder(target);
    write_file_atomically(folder.file("summary.json"), "second");
    fs::create_directories(folder.file("sub"));
    write_file_atomically(folder.file("sub/new"), "n");
    folder.commit();
  }
  EXPECT_EQ(read_file(target + "/summary.json"), "second");
  EXPECT_EQ(read_file(target + "/notes.txt"), "the user's");
  EXPECT_EQ(names(target + "/sub"), (std::vector<std::string>{"new", "old"}));
  EXPECT_EQ(names(dir), (std::vector<std::string>{"out"}));
  fs::remove_all(dir);
}

TEST(AtomicFolder, AKilledWriterLeavesNothingAtTheTarget) {
  const fs::path dir = fresh_dir();
  const std::string target = (dir / "trial").string();
  const pid_t pid = ::fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    AtomicFolder folder(target);
    write_file_atomically(folder.file("summary.json"), "{}");
    ::raise(SIGKILL);
    ::_exit(1);
  }
  int status = 0;
  ASSERT_EQ(::waitpid(pid, &status, 0), pid);
  ASSERT_TRUE(WIFSIGNALED(status));
  EXPECT_FALSE(fs::exists(target));
  const auto left = names(dir);
  ASSERT_EQ(left.size(), 1u);
  EXPECT_EQ(left[0].rfind(".trial.tmp-", 0), 0u) << "only the hidden temporary folder: " << left[0];
  fs::remove_all(dir);
}

TEST(AtomicFolder, ATrailingSlashOrDotsNameTheSameFolder) {
  const fs::path dir = fresh_dir();
  for (const std::string& spelling : {(dir / "out/").string(), (dir / "x/../out/.").string()}) {
    AtomicFolder folder(spelling);
    EXPECT_EQ(fs::path(folder.path()).parent_path(), dir) << spelling;
    write_file_atomically(folder.file("f"), spelling);
    folder.commit();
    EXPECT_EQ(read_file((dir / "out" / "f").string()), spelling);
  }
  EXPECT_EQ(names(dir), (std::vector<std::string>{"out"}));
  fs::remove_all(dir);
}

TEST(AtomicFolder, BadTargetsAreFileErrorsNamingThem) {
  const fs::path dir = fresh_dir();
  const std::string file = (dir / "file").string();
  write_file_atomically(file, "x");
  for (const std::string& bad : {file, file + "/", file + "/under", std::string(), std::string("/")}) {
    try {
      AtomicFolder folder(bad);
      ADD_FAILURE() << "accepted " << bad;
    } catch (const FileError& e) {
      EXPECT_EQ(e.path(), bad);
    }
  }
  // The target turned into a file while the set was written.
  AtomicFolder folder((dir / "late").string());
  write_file_atomically(folder.file("a"), "1");
  write_file_atomically((dir / "late").string(), "in the way");
  EXPECT_THROW(folder.commit(), FileError);
  EXPECT_FALSE(folder.committed());
  fs::remove_all(dir);
}

}  // namespace
}  // namespace fhdrl
