// kill -9 in the middle of a model or data set write leaves the file that was there: a child
// process rewrites a large model file (and a large sample set file) over and over with the
// project's writer (the container writer under proto_convert::WriteModelFile and
// data::WriteSampleFile: a temporary file, fsync, rename, with the payloads those encode), the
// parent SIGKILLs it at a random moment, then reads the file back with the project's readers (every
// checksum checked) and requires one of the two complete versions. The test also requires that some
// kills landed inside a write (a temporary file was left), so that it cannot pass by killing only
// between writes.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <functional>
#include <random>
#include <string>
#include <thread>

#include "core/data/container_file.h"
#include "core/data/sample_file.h"
#include "core/nn/model.h"
#include "proto/convert/model_file.h"
#include "tests/support/synthetic_samples.h"
#include "tests/support/temp_dir.h"

namespace mirage {
namespace {

namespace fs = std::filesystem;

constexpr int kKills = 25;

// A model of about 17 MB (722 -> 2048 -> 2048 -> 2), 'seed' telling versions apart.
nn::Model BigModel(uint64_t seed) {
  nn::Model m;
  m.name = "big";
  nn::Architecture arch;
  arch.layers = {{2048, nn::Activation::kLeakyRelu},
                 {2048, nn::Activation::kLeakyRelu},
                 {2, nn::Activation::kIdentity}};
  m.mlp = nn::Mlp(arch);
  m.mlp.Initialize(seed);
  m.input_mean = Eigen::VectorXf::Zero(arch.inputs);
  m.input_std = Eigen::VectorXf::Ones(arch.inputs);
  m.output_mean = Eigen::VectorXf::Zero(2);
  m.output_std = Eigen::VectorXf::Ones(2);
  return m;
}

// Forks a child that runs 'write(k)' for k = 0, 1, 2, ... until killed; kills it with SIGKILL
// after a random 1-120 ms; then 'check()' must hold. Returns how many kills left a temporary
// file beside 'path' (landed inside a write); removes those before the next round.
int KillDuringWrites(const std::string& path, const std::function<void(int)>& write,
                     const std::function<void()>& check) {
  std::mt19937 rng(42);
  int inside = 0;
  for (int round = 0; round < kKills; ++round) {
    const pid_t child = fork();
    if (child == 0) {
      for (int k = 0;; ++k) write(k);
    }
    std::this_thread::sleep_for(
        std::chrono::microseconds(std::uniform_int_distribution<int>(1000, 120000)(rng)));
    kill(child, SIGKILL);
    int status = 0;
    waitpid(child, &status, 0);
    EXPECT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL) << "round " << round;
    check();
    bool left = false;
    for (const auto& entry : fs::directory_iterator(fs::path(path).parent_path())) {
      if (entry.path().filename().string().rfind(fs::path(path).filename().string() + ".tmp.", 0) ==
          0) {
        left = true;
        fs::remove(entry.path());
      }
    }
    inside += left ? 1 : 0;
  }
  return inside;
}

TEST(KillDuringWriteTest, AModelFileIsAlwaysOneCompleteVersion) {
  testing::ScopedTestDir dir;
  const std::string path = dir.path() + "/big.model";
  const nn::Model a = BigModel(1);
  const nn::Model b = BigModel(2);
  const std::string va = nn::ModelVersion(a);
  const std::string vb = nn::ModelVersion(b);
  ASSERT_NE(va, vb);
  ASSERT_TRUE(proto_convert::WriteModelFile(path, a).ok());
  // What WriteModelFile writes (the validated model's payload in a container, atomically),
  // encoded once up front: encoding takes longer than writing, and the kills are meant for the
  // writes.
  const std::string payload[2] = {proto_convert::EncodeModelPayload(b),
                                  proto_convert::EncodeModelPayload(a)};
  const int inside = KillDuringWrites(
      path,
      [&](int k) { (void)data::WriteContainerFile(path, data::FileKind::kModel, payload[k % 2]); },
      [&] {
        absl::StatusOr<nn::Model> read = proto_convert::ReadModelFile(path);
        ASSERT_TRUE(read.ok()) << read.status();
        const std::string v = nn::ModelVersion(*read);
        EXPECT_TRUE(v == va || v == vb) << v;
      });
  std::printf("measured: %d of %d kills landed inside a model write\n", inside, kKills);
  EXPECT_GE(inside, 3);
}

TEST(KillDuringWriteTest, ASampleSetFileIsAlwaysOneCompleteVersion) {
  testing::ScopedTestDir dir;
  const std::string path = dir.path() + "/big.samples";
  const data::SampleSet a = testing::KnownFunctionSamples(12000, 720, 1);  // about 35 MB
  const data::SampleSet b = testing::KnownFunctionSamples(12000, 720, 2);
  ASSERT_NE(a.ranges, b.ranges);
  ASSERT_TRUE(data::WriteSampleFile(path, a).ok());
  // What WriteSampleFile writes, encoded once up front (as for the model above).
  const std::string payload[2] = {data::EncodeSamplePayload(b), data::EncodeSamplePayload(a)};
  const int inside = KillDuringWrites(
      path,
      [&](int k) {
        (void)data::WriteContainerFile(path, data::FileKind::kTrainingSamples, payload[k % 2]);
      },
      [&] {
        absl::StatusOr<data::SampleSet> read = data::ReadSampleFile(path);
        ASSERT_TRUE(read.ok()) << read.status();
        EXPECT_TRUE(read->ranges == a.ranges || read->ranges == b.ranges);
      });
  std::printf("measured: %d of %d kills landed inside a sample set write\n", inside, kKills);
  EXPECT_GE(inside, 3);
}

}  // namespace
}  // namespace mirage
