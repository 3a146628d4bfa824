#include <fhdrl/core/error.hpp>
#include <fhdrl/io/atomic_file.hpp>
#include <fhdrl/viz/trajectory_figure.hpp>

#include <gtest/gtest.h>

#include <csignal>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include "scratch_dir.hpp"

namespace fhdrl {
namespace {

namespace fs = std::filesystem;

fs::path fresh_dir() { return test::fresh_dir("fhdrl_video"); }

std::vector<std::string> names(const fs::path& dir) { return test::entry_names(dir); }

cv::Mat frame(int i) { return cv::Mat(64, 96, CV_8UC3, cv::Scalar(i * 20 % 255, 100, 200)); }

TEST(VideoRecorder, TheVideoAppearsAtItsPathOnlyWhenFinished) {
  const fs::path dir = fresh_dir();
  const std::string path = (dir / "run.mp4").string();
  VideoRecorder video(path, 10.0);
  for (int i = 0; i < 5; ++i) video.add(frame(i));
  EXPECT_FALSE(fs::exists(path)) << "an unfinished video at the requested path";
  const auto during = names(dir);
  ASSERT_EQ(during.size(), 1u);
  EXPECT_EQ(during[0].rfind(".run.mp4.partial-", 0), 0u) << during[0];
  EXPECT_EQ(fs::path(during[0]).extension(), ".mp4") << "keeps the extension OpenCV picks the container by";
  video.close();
  EXPECT_EQ(names(dir), (std::vector<std::string>{"run.mp4"}));
  const std::string bytes = read_file(path);
  EXPECT_NE(bytes.find("moov"), std::string::npos) << "a finished mp4 has its index";
  EXPECT_EQ(video.frames(), 5);
  // The mode any new file gets here (the umask's), not a temporary file's 0600.
  std::ofstream((dir / "plain").string()) << "x";
  struct stat video_mode {}, plain_mode {};
  ASSERT_EQ(::stat(path.c_str(), &video_mode), 0);
  ASSERT_EQ(::stat((dir / "plain").c_str(), &plain_mode), 0);
  EXPECT_EQ(video_mode.st_mode & 0777, plain_mode.st_mode & 0777);
  fs::remove_all(dir);
}

TEST(VideoRecorder, AFailedOrKilledRunLeavesNothingAtThePath) {
  const fs::path dir = fresh_dir();
  const std::string path = (dir / "run.mp4").string();
  {
    VideoRecorder video(path, 10.0);
    video.add(frame(0));
  }  // destroyed unclosed: the trial threw
  EXPECT_TRUE(names(dir).empty());
  const pid_t pid = ::fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    VideoRecorder video(path, 10.0);
    for (int i = 0; i < 3; ++i) video.add(frame(i));
    ::raise(SIGKILL);
    ::_exit(1);
  }
  int status = 0;
  ASSERT_EQ(::waitpid(pid, &status, 0), pid);
  ASSERT_TRUE(WIFSIGNALED(status));
  EXPECT_FALSE(fs::exists(path));
  fs::remove_all(dir);
}

TEST(VideoRecorder, BadPathsNameThemselves) {
  const fs::path dir = fresh_dir();
  EXPECT_THROW(VideoRecorder((dir / "missing" / "a.mp4").string(), 10.0), FileError);
  EXPECT_THROW(VideoRecorder(dir.string(), 10.0), FileError);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace fhdrl
