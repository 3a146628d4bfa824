// Fault injection: a training run killed (SIGKILL) at any point of a checkpoint save leaves the
// previous checkpoint whole, and a run resumed from it continues exactly as if it had stopped there.
#include "nn/nn_test_util.hpp"

#include <fhdrl/core/error.hpp>
#include <fhdrl/io/atomic_file.hpp>
#include <fhdrl/io/csv.hpp>
#include <fhdrl/io/safetensors.hpp>
#include <fhdrl/learning/td3_trainer.hpp>

#include <gtest/gtest.h>

#include <csignal>
#include <filesystem>
#include <sstream>
#include <string>

#include <sys/wait.h>
#include <unistd.h>

namespace fhdrl {
namespace {

namespace fs = std::filesystem;

constexpr int kFilesPerCheckpoint = 12;  // 6 networks, 3 optimizers, replay buffer, td3 and trainer JSON

Td3TrainingConfig tiny_config(std::int64_t total_steps) {
  Td3TrainingConfig c;
  c.env.arena_size = 4.0;
  c.env.episode_time = 8.0;
  c.env.sim.obstacles.count = 1;
  c.td3.actor_hidden = {8};
  c.td3.critic_hidden = {8};
  c.td3.batch_size = 16;
  c.td3.buffer_capacity = 4000;
  c.total_steps = total_steps;
  c.start_steps = 40;
  c.eval_every = 0;
  c.eval_episodes = 1;
  c.checkpoint_every = 100;
  c.log_every = 50;
  c.seed = 7;
  return c;
}

EvalResult train(std::int64_t total_steps, const std::string& out, const std::string& resume = "",
                 CheckpointHook hook = nullptr) {
  std::ostringstream log;
  return train_td3(tiny_config(total_steps), {out, resume, "", std::move(hook)}, log);
}

// Runs a 300-step training in a child that SIGKILLs itself after `calls` checkpoint-hook calls.
void train_and_die(const std::string& out, int calls) {
  const pid_t pid = ::fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    int seen = 0;
    try {
      train(300, out, "", [&](const std::string&) {
        if (++seen == calls) ::raise(SIGKILL);
      });
    } catch (...) {
      ::_exit(2);
    }
    ::_exit(1);  // the hook never fired
  }
  int status = 0;
  ASSERT_EQ(::waitpid(pid, &status, 0), pid);
  ASSERT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL) << "child status " << status;
}

std::int64_t adam_steps(const std::string& path) {
  return std::stoll(read_safetensors(path).metadata.at("fhdrl.adam_step"));
}

// The checkpoint's counters agree with each other: one transition per step, one critic update
// per step from batch_size on, an actor update every policy_delay-th.
void expect_consistent(const std::string& checkpoint_dir, std::int64_t step) {
  Td3TrainingConfig config = tiny_config(300);
  config.td3.obs_dim = config.env.observation.obs_dim();
  Rng rng(1);
  Td3 td3(config.td3, rng);
  const std::string dir = resolve_checkpoint_dir(checkpoint_dir);
  const TrainerState state = load_training_checkpoint(dir, td3);
  EXPECT_EQ(state.step, step);
  EXPECT_EQ(static_cast<std::int64_t>(td3.buffer().size()), state.step);
  EXPECT_EQ(td3.critic_updates(), state.step - config.td3.batch_size + 1);
  EXPECT_EQ(td3.actor_updates(), td3.critic_updates() / config.td3.policy_delay);
  EXPECT_EQ(adam_steps(dir + "/critic1_adam.safetensors"), td3.critic_updates());
  EXPECT_EQ(adam_steps(dir + "/actor_adam.safetensors"), td3.actor_updates());
}

class CheckpointKill : public ::testing::TestWithParam<int> {};

TEST_P(CheckpointKill, LeavesThePreviousCheckpointAndResumesExactly) {
  test::TempDir dir;
  // The reference: stopped cleanly at the first checkpoint (step 100), then resumed to 300.
  const std::string ref = dir.file("ref.safetensors");
  train(100, ref);
  train(300, ref, dir.file("ref_checkpoint"));

  // Killed in the middle of the second checkpoint (step 200): after `GetParam()` of its hook calls.
  const std::string out = dir.file("run.safetensors");
  train_and_die(out, kFilesPerCheckpoint + GetParam());
  const std::string checkpoint = dir.file("run_checkpoint");
  expect_consistent(checkpoint, 100);
  const EvalResult resumed = train(300, out, checkpoint);
  EXPECT_EQ(resumed.episodes, 1);
  expect_consistent(checkpoint, 300);
  EXPECT_FALSE(fs::exists(checkpoint + ".old"));
  for (const auto& entry : fs::directory_iterator(dir.path()))
    EXPECT_EQ(entry.path().filename().string().find("run_checkpoint.tmp-"), std::string::npos) << entry.path();

  EXPECT_EQ(read_file(out), read_file(ref)) << "the resumed actor differs from the uninterrupted one";
  for (const char* log : {"_episodes.csv", "_losses.csv"})
    EXPECT_EQ(read_file(dir.file(std::string("run") + log)), read_file(dir.file(std::string("ref") + log))) << log;
  const std::string eval_csv = read_file(dir.file("run_eval.csv"));
  EXPECT_EQ(eval_csv.rfind("step,episodes,", 0), 0u) << "one header, first";
  EXPECT_EQ(eval_csv.find("step,episodes,", 1), std::string::npos);
}

// 1..11: inside Td3::save_checkpoint's files; 12: after trainer.json, before the renames;
// 13: after the old checkpoint was renamed away and before the new one took its place.
INSTANTIATE_TEST_SUITE_P(AfterEachFile, CheckpointKill, ::testing::Values(1, 5, 10, 11, 12, 13));

// A run killed before its logs' first rows reached the disk left them empty, or with a row cut
// short; the resumed run writes the header once and continues the rows exactly.
TEST(TrainingLogs, ResumeRestoresAnEmptiedHeaderAndDropsACutRow) {
  test::TempDir dir;
  const std::string ref = dir.file("ref.safetensors");
  train(100, ref);
  train(300, ref, dir.file("ref_checkpoint"));

  const std::string out = dir.file("run.safetensors");
  train(100, out);
  write_file_atomically(dir.file("run_episodes.csv"), "");  // killed before anything was written
  const std::string losses = read_file(dir.file("run_losses.csv"));
  write_file_atomically(dir.file("run_losses.csv"), losses + "15");  // a row "150,..." cut short by the kill
  train(300, out, dir.file("run_checkpoint"));

  const std::string ref_episodes = read_file(dir.file("ref_episodes.csv"));
  const std::string episodes = read_file(dir.file("run_episodes.csv"));
  EXPECT_EQ(episodes.rfind("episode,step,", 0), 0u) << "the header is back, first";
  EXPECT_EQ(episodes.find("episode,step,", 1), std::string::npos) << "once";
  // The rows before the checkpoint were lost with the file; the rest continue as uninterrupted.
  const std::string ref_after = ref_episodes.substr(ref_episodes.find('\n') + 1);
  const std::string run_rows = episodes.substr(episodes.find('\n') + 1);
  ASSERT_FALSE(run_rows.empty());
  EXPECT_EQ(ref_after.substr(ref_after.size() - run_rows.size()), run_rows);
  EXPECT_EQ(read_file(dir.file("run_losses.csv")), read_file(dir.file("ref_losses.csv")));
}

// Every row is on disk as soon as it is added: a kill right after leaves the header and the rows.
TEST(TrainingLogs, RowsSurviveAKillAtOnce) {
  test::TempDir dir;
  const std::string path = dir.file("log.csv");
  const pid_t pid = ::fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    CsvLog log(path, {"step", "value"}, false);
    log.add({"1", "0.5"});
    log.add({"2", "0.25"});
    ::raise(SIGKILL);
    ::_exit(1);
  }
  int status = 0;
  ASSERT_EQ(::waitpid(pid, &status, 0), pid);
  ASSERT_TRUE(WIFSIGNALED(status));
  EXPECT_EQ(read_file(path), "step,value\n1,0.5\n2,0.25\n");
  {
    CsvLog resumed(path, {"step", "value"}, true);
    resumed.add({"3", "0.125"});
  }
  EXPECT_EQ(read_file(path), "step,value\n1,0.5\n2,0.25\n3,0.125\n") << "appended, header once";
  { CsvLog fresh(path, {"step", "value"}, false); }
  EXPECT_EQ(read_file(path), "step,value\n") << "a new run starts the log again";
  EXPECT_THROW(CsvLog(dir.path().string(), {"a"}, true), FileError);
  EXPECT_THROW(CsvLog(dir.file("no/such/log.csv"), {"a"}, true), FileError);
}

TEST(TrainingCheckpoint, ResolvesTheOldFolderWhenKilledBetweenTheRenames) {
  test::TempDir dir;
  const std::string ck = dir.file("ck");
  EXPECT_THROW(resolve_checkpoint_dir(ck), FileError);
  fs::create_directories(ck + ".old");
  EXPECT_EQ(resolve_checkpoint_dir(ck), ck + ".old");
  EXPECT_EQ(resolve_checkpoint_dir(ck + "/"), ck + ".old");
  fs::create_directories(ck);
  EXPECT_EQ(resolve_checkpoint_dir(ck), ck);
}

}  // namespace
}  // namespace fhdrl
