#pragma once
// Test-only: where the built apps are and how to run one, collecting its output and exit status.
#include <sys/wait.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>

namespace fhdrl::test {

// The app `name` (e.g. "fhdrl_train") of this build. ctest may not pass FHDRL_BIN_DIR (see the
// report on tests/CMakeLists.txt); the apps sit in the build folder, one level above this
// executable's tests/ folder.
inline std::string app_binary(const std::string& name) {
  if (const char* dir = std::getenv("FHDRL_BIN_DIR")) return std::string(dir) + "/" + name;
  return (std::filesystem::read_symlink("/proc/self/exe").parent_path().parent_path() / name).string();
}

struct AppRun {
  int status = -1;     // exit status; -1 when it did not exit normally or could not start
  std::string output;  // stdout, and stderr unless it was dropped
};

// Runs `app_binary(name) args` through the shell and waits for it.
inline AppRun run_app(const std::string& name, const std::string& args, bool merge_stderr = true) {
  AppRun r;
  const std::string cmd = app_binary(name) + " " + args + (merge_stderr ? " 2>&1" : " 2>/dev/null");
  FILE* pipe = ::popen(cmd.c_str(), "r");
  if (pipe == nullptr) return r;
  char buf[4096];
  for (std::size_t n; (n = std::fread(buf, 1, sizeof buf, pipe)) > 0;) r.output.append(buf, n);
  const int raw = ::pclose(pipe);
  r.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
  return r;
}

}  // namespace fhdrl::test
