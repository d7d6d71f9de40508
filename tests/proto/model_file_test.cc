#include "proto/convert/model_file.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/common/atomic_file.h"
#include "core/data/container_file.h"
#include "mirage/model/v1/model.pb.h"
#include "tests/support/temp_dir.h"

namespace mirage::proto_convert {
namespace {

using ::testing::HasSubstr;

// A small valid model with distinct numbers everywhere.
nn::Model SmallModel() {
  nn::Model m;
  m.name = "test-model";
  m.encoding.lidar = geometry::LidarSpec::Ust10lx(2.0);
  m.encoding.lidar.beams = 12;
  m.encoding.lidar.angle_increment = 0.4;
  m.encoding.use_velocity = true;
  nn::Architecture arch;
  arch.inputs = m.encoding.size();
  arch.layers = {
      {9, nn::Activation::kLeakyRelu}, {5, nn::Activation::kTanh}, {2, nn::Activation::kIdentity}};
  m.mlp = nn::Mlp(arch);
  m.mlp.Initialize(7);
  m.input_mean = Eigen::VectorXf::LinSpaced(arch.inputs, 0.1f, 1.0f);
  m.input_std = Eigen::VectorXf::LinSpaced(arch.inputs, 0.5f, 2.0f);
  m.output_mean.resize(2);
  m.output_mean << 0.4f, -0.1f;
  m.output_std.resize(2);
  m.output_std << 0.2f, 0.8f;
  m.provenance.dataset = "d0.4";
  m.provenance.seed = 42;
  m.provenance.best_epoch = 3;
  m.provenance.val_loss = 0.125;
  m.provenance.code_version = "0.1.0";
  return m;
}

robot::Twist Infer(const nn::Model& m) {
  std::vector<float> ranges(m.encoding.lidar.beams);
  for (size_t i = 0; i < ranges.size(); ++i) ranges[i] = 0.3f + 0.1f * static_cast<float>(i);
  nn::Predictor p(m);
  return p.Predict(ranges.data(), {0.6, 0.8}, {0.3, -0.2});
}

TEST(ModelFileTest, RoundTripGivesIdenticalOutputs) {
  const testing::ScopedTestDir dir;
  const std::string path = dir.path() + "/m.model";
  const nn::Model m = SmallModel();
  ASSERT_TRUE(WriteModelFile(path, m).ok());
  absl::StatusOr<nn::Model> back = ReadModelFile(path);
  ASSERT_TRUE(back.ok()) << back.status();
  EXPECT_EQ(back->name, "test-model");
  EXPECT_TRUE(back->encoding.use_velocity);
  EXPECT_EQ(back->encoding.lidar.beams, 12);
  for (size_t l = 0; l < m.mlp.weights().size(); ++l) {
    EXPECT_EQ(back->mlp.weights()[l], m.mlp.weights()[l]);
    EXPECT_EQ(back->mlp.biases()[l], m.mlp.biases()[l]);
    EXPECT_EQ(back->mlp.architecture().layers[l].activation,
              m.mlp.architecture().layers[l].activation);
  }
  const robot::Twist a = Infer(m), b = Infer(*back);
  EXPECT_EQ(a.v, b.v);
  EXPECT_EQ(a.w, b.w);
  EXPECT_EQ(back->provenance.seed, 42u);
  EXPECT_EQ(back->provenance.val_loss, 0.125);
  EXPECT_EQ(back->provenance.dataset, "d0.4");
}

TEST(ModelFileTest, TruncationsAtManyOffsetsAreRefused) {
  const testing::ScopedTestDir dir;
  const std::string path = dir.path() + "/m.model", cut = dir.path() + "/cut.model";
  ASSERT_TRUE(WriteModelFile(path, SmallModel()).ok());
  const std::string bytes = *common::ReadFile(path);
  int refused = 0;
  for (size_t n = 0; n < bytes.size(); n += (n < 64 ? 1 : 7)) {
    ASSERT_TRUE(common::WriteFileAtomically(cut, bytes.substr(0, n)).ok());
    absl::StatusOr<nn::Model> m = ReadModelFile(cut);
    ASSERT_FALSE(m.ok()) << "truncated to " << n << " bytes";
    EXPECT_THAT(std::string(m.status().message()), HasSubstr(cut));
    ++refused;
  }
  EXPECT_GT(refused, 100);
}

TEST(ModelFileTest, FlippedBytesAreRefused) {
  const testing::ScopedTestDir dir;
  const std::string path = dir.path() + "/m.model", bad = dir.path() + "/bad.model";
  ASSERT_TRUE(WriteModelFile(path, SmallModel()).ok());
  const std::string bytes = *common::ReadFile(path);
  for (size_t i = 0; i < bytes.size(); i += 13) {
    std::string copy = bytes;
    copy[i] = static_cast<char>(copy[i] ^ 0x20);
    ASSERT_TRUE(common::WriteFileAtomically(bad, copy).ok());
    EXPECT_FALSE(ReadModelFile(bad).ok()) << "byte " << i;
  }
}

TEST(ModelFileTest, MismatchedContentsAreRefusedWithTheReason) {
  // Well-formed containers around messages that disagree with themselves.
  const testing::ScopedTestDir dir;
  const std::string path = dir.path() + "/m.model";
  auto refused = [&](const std::function<void(mirage::model::v1::Model*)>& edit) {
    mirage::model::v1::Model m;
    EXPECT_TRUE(m.ParseFromString(EncodeModelPayload(SmallModel())));
    edit(&m);
    EXPECT_TRUE(data::WriteContainerFile(path, data::FileKind::kModel, m.SerializeAsString()).ok());
    absl::StatusOr<nn::Model> back = ReadModelFile(path);
    EXPECT_FALSE(back.ok());
    return back.ok() ? std::string() : std::string(back.status().message());
  };
  EXPECT_THAT(refused([](auto* m) { m->mutable_layers(1)->mutable_weights()->RemoveLast(); }),
              HasSubstr("weights"));
  EXPECT_THAT(refused([](auto* m) { m->mutable_input()->mutable_lidar()->set_beams(13); }),
              HasSubstr("expected inputs"));
  EXPECT_THAT(refused([](auto* m) { m->set_format_version(2); }), HasSubstr("not supported"));
  EXPECT_THAT(refused([](auto* m) { m->mutable_normalization()->set_input_std(0, 0.0f); }),
              HasSubstr("positive std"));
  EXPECT_THAT(refused([](auto* m) { m->mutable_layers(0)->set_weights(3, NAN); }),
              HasSubstr("non-finite"));
  EXPECT_THAT(refused([](auto* m) { m->mutable_layers(2)->set_units(3); }), HasSubstr("layer"));
  EXPECT_THAT(refused([](auto* m) { m->mutable_provenance()->set_technique("magic"); }),
              HasSubstr("technique"));
  EXPECT_THAT(refused([](auto* m) { m->mutable_input()->set_goal_encoding("polar"); }),
              HasSubstr("goal encoding"));
}

TEST(ModelFileTest, WrongKindAndForeignFiles) {
  const testing::ScopedTestDir dir;
  const std::string path = dir.path() + "/run.mrg";
  ASSERT_TRUE(data::WriteContainerFile(path, data::FileKind::kRecordedRun, "x").ok());
  absl::StatusOr<nn::Model> m = ReadModelFile(path);
  EXPECT_THAT(std::string(m.status().message()), HasSubstr("expected a model"));
  ASSERT_TRUE(common::WriteFileAtomically(path, "not a model at all, just text").ok());
  EXPECT_THAT(std::string(ReadModelFile(path).status().message()),
              HasSubstr("not a Mirage data file"));
}

TEST(ModelFileTest, InvalidModelsAreNotWritten) {
  const testing::ScopedTestDir dir;
  const std::string path = dir.path() + "/m.model";
  ASSERT_TRUE(WriteModelFile(path, SmallModel()).ok());
  nn::Model bad = SmallModel();
  bad.output_std(0) = -1.0f;
  EXPECT_EQ(WriteModelFile(path, bad).code(), absl::StatusCode::kInvalidArgument);
  EXPECT_TRUE(ReadModelFile(path).ok()) << "the old file must survive";
  EXPECT_THAT(testing::ListDir(dir.path()), ::testing::ElementsAre("m.model"));
}

}  // namespace
}  // namespace mirage::proto_convert
