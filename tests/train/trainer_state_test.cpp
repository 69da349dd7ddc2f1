// The trainer's checkpoint entries (train/trainer_state.h), the CSV logs' resume repair
// (train/csv_log.h) and what a run directory holds (train/run_status.h).
#include "train/trainer_state.h"

#include <gtest/gtest.h>
#include <torch/torch.h>

#include <fstream>

#include "model/checkpoint.h"
#include "test_util.h"
#include "train/csv_log.h"
#include "train/run_status.h"
#include "train/trainer.h"
#include "util/error.h"
#include "util/files.h"

namespace rpr {
namespace {

// A checkpoint holding only a "trainer" entry with every key, in format `format`.
void write_trainer_only(const std::string& path, int64_t format, int64_t epoch,
                        const std::string& yaml) {
  torch::serialize::OutputArchive trainer;
  trainer.write("format", c10::IValue(format));
  for (const char* key :
       {"step", "epoch", "batch", "epoch_steps", "best_epoch", "steps_per_epoch", "world_size"}) {
    trainer.write(key, c10::IValue(std::string(key) == "epoch" ? epoch : int64_t{1}));
  }
  for (const char* key :
       {"epoch_loss", "epoch_loss_t", "epoch_loss_q", "epoch_seconds", "best_score"}) {
    trainer.write(key, c10::IValue(0.5));
  }
  trainer.write("config_hash", c10::IValue(config_hash(yaml)));
  torch::serialize::OutputArchive checkpoint;
  checkpoint.write("trainer", trainer);
  save_archive(checkpoint, path);
}

TEST(TrainerEntry, RoundTripsAndRefusesAnotherFormat) {
  test::TempDir dir;
  TrainerState state;
  state.step = 17;
  state.epoch = 2;
  state.batch = 3;
  state.epoch_loss = 1.25;
  state.best_score = 0.75;
  state.best_epoch = 2;
  TrainerRunInfo run;
  run.steps_per_epoch = 7;
  run.world_size = 2;
  run.config_hash = config_hash("a: 1\n");
  torch::serialize::OutputArchive out;
  write_trainer_entry(out, state, run);
  save_archive(out, dir.file("ok.pt"));
  torch::serialize::InputArchive in = open_archive(dir.file("ok.pt"));
  TrainerRunInfo read_run;
  const TrainerState read = read_trainer_entry(in, dir.file("ok.pt"), &read_run);
  EXPECT_EQ(read.step, 17);
  EXPECT_EQ(read.epoch, 2);
  EXPECT_EQ(read.batch, 3);
  EXPECT_EQ(read.epoch_loss, 1.25);
  EXPECT_EQ(read.best_score, 0.75);
  EXPECT_EQ(read_run.steps_per_epoch, 7);
  EXPECT_EQ(read_run.world_size, 2);
  EXPECT_EQ(read_run.config_hash, run.config_hash);

  // A checkpoint of a newer format is refused by name, not read as if it were this one.
  write_trainer_only(dir.file("newer.pt"), kTrainerFormat + 1, 1, "a: 1\n");
  torch::serialize::InputArchive newer = open_archive(dir.file("newer.pt"));
  try {
    read_trainer_entry(newer, dir.file("newer.pt"), &read_run);
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find(dir.file("newer.pt") + ": training checkpoint format " +
                           std::to_string(kTrainerFormat + 1) + ", this rpr reads format " +
                           std::to_string(kTrainerFormat)),
              std::string::npos)
        << message;
  }
}

TEST(TrainerEntry, MissingRngStateIsRefusedUnlessAllowed) {
  test::TempDir dir;
  write_trainer_only(dir.file("no_rng.pt"), kTrainerFormat, 1, "a: 1\n");
  torch::serialize::InputArchive archive = open_archive(dir.file("no_rng.pt"));
  try {
    read_rng_entry(archive, dir.file("no_rng.pt"), /*allow_missing=*/false);
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find(dir.file("no_rng.pt") + ": training checkpoint lacks the random "
                                                   "generator state"),
              std::string::npos)
        << message;
  }
  EXPECT_FALSE(read_rng_entry(archive, dir.file("no_rng.pt"), /*allow_missing=*/true));

  // With the entry, the generator continues where it was saved.
  torch::manual_seed(11);
  torch::serialize::OutputArchive out;
  write_rng_entry(out);
  save_archive(out, dir.file("rng.pt"));
  const torch::Tensor expected = torch::rand({4});
  torch::manual_seed(12);
  torch::serialize::InputArchive in = open_archive(dir.file("rng.pt"));
  EXPECT_TRUE(read_rng_entry(in, dir.file("rng.pt"), false));
  EXPECT_TRUE(torch::equal(torch::rand({4}), expected));
}

TEST(CsvLog, ResumeDropsATornLastLineAndStepsThatAreNotWholeNumbers) {
  test::TempDir dir;
  const std::string path = dir.file("log.csv");
  test::write_file(path,
                   "step,loss\n"
                   "1,0.5\n"
                   "2,0.4\n"
                   "12abc,0.3\n"  // not a step
                   "3,0.3\n"
                   "4,0.2\n"  // past the checkpoint (step 3)
                   "3,0.2");  // torn by a kill: no newline
  CsvLog log(path, "step,loss");
  log.open(/*resume=*/true, /*max_step=*/3, /*step_column=*/0);
  EXPECT_EQ(log.dropped_rows(), 3u);
  log.append("4,0.25");
  EXPECT_EQ(read_file(path), "step,loss\n1,0.5\n2,0.4\n3,0.3\n4,0.25\n");

  // A torn line with a step in range is dropped too; a fresh run keeps the header only.
  test::write_file(path, "step,loss\n1,0.5\n2,0.");
  CsvLog again(path, "step,loss");
  again.open(true, 5, 0);
  EXPECT_EQ(read_file(path), "step,loss\n1,0.5\n");
  CsvLog fresh(path, "step,loss");
  fresh.open(false, 5, 0);
  EXPECT_EQ(read_file(path), "step,loss\n");
}

TEST(RunStatus, ReuseOnlyAFinishedRunOfTheSameConfiguration) {
  test::TempDir dir;
  const std::string run = dir.file("run");
  EXPECT_EQ(run_status(run, "a: 1\n", 2).state, RunState::kEmpty);
  ensure_directory(join_path(run, "checkpoints"));
  const std::string last = join_path(run, kLastCheckpointFile);

  write_trainer_only(last, kTrainerFormat, 2, "a: 1\n");  // epoch 2 of 2 done
  EXPECT_EQ(run_status(run, "a: 1\n", 2).state, RunState::kFinished);
  EXPECT_EQ(run_status(run, "a: 1\n", 3).state, RunState::kUnfinished);  // more epochs asked

  write_trainer_only(last, kTrainerFormat, 1, "a: 1\n");  // interrupted in epoch 2
  const RunStatus interrupted = run_status(run, "a: 1\n", 2);
  EXPECT_EQ(interrupted.state, RunState::kUnfinished);
  EXPECT_EQ(interrupted.epoch, 1);

  write_trainer_only(last, kTrainerFormat, 2, "a: 2\n");  // another configuration
  const RunStatus other = run_status(run, "a: 1\n", 2);
  EXPECT_EQ(other.state, RunState::kOtherConfig);
  EXPECT_NE(other.detail.find(config_hash("a: 2\n")), std::string::npos) << other.detail;

  write_trainer_only(last, kTrainerFormat + 1, 2, "a: 1\n");  // a newer rpr's
  EXPECT_EQ(run_status(run, "a: 1\n", 2).state, RunState::kUnreadable);
  test::write_file(last, "PK torn");
  const RunStatus torn = run_status(run, "a: 1\n", 2);
  EXPECT_EQ(torn.state, RunState::kUnreadable);
  EXPECT_NE(torn.detail.find(last), std::string::npos) << torn.detail;
}

}  // namespace
}  // namespace rpr
