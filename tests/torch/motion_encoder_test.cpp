// The FID motion encoder: InfoNCE training lowers its loss, the file round
// trips, features are deterministic and tell clips apart, and files that are
// not an encoder are refused by name.
#include "model/motion_encoder.h"

#include <gtest/gtest.h>
#include <torch/torch.h>

#include <cstdio>
#include <filesystem>

#include "io/model_file.h"
#include "train/encoder_train.h"
#include "train_fixtures.h"

namespace mofa {
namespace {

EncoderConfig tiny_encoder() {
  EncoderConfig c;
  c.frames = 60;
  c.d_model = 32;
  c.layers = 1;
  c.heads = 2;
  c.ff = 64;
  c.features = 16;
  return c;
}

std::string temp_path(const std::string& name) {
  return (std::filesystem::temp_directory_path() / (name + "." + std::to_string(::getpid()))).string();
}

TEST(MotionEncoder, TrainsSavesLoadsAndEmbeds) {
  torch::set_num_threads(1);
  TrainData data;
  std::string error;
  ASSERT_TRUE(build_train_data(test::tiny_corpus(24), TrainDataOptions{}, &data, &error)) << error;
  EncoderTrainOptions o;
  o.steps = 40;
  o.batch = 16;
  o.lr = 1e-3;
  std::vector<float> losses;
  float top1 = -1;
  const std::string path = temp_path("encoder.mofa");
  ASSERT_TRUE(train_motion_encoder(
      data, tiny_encoder(), o, path, 0,
      [&](const EncoderTrainProgress& p) {
        losses.push_back(p.loss);
        if (p.val_top1 >= 0) top1 = p.val_top1;
        return true;
      },
      &error))
      << error;
  ASSERT_EQ(losses.size(), 40u);
  const float first = (losses[0] + losses[1] + losses[2]) / 3,
              last = (losses[37] + losses[38] + losses[39]) / 3;
  EXPECT_LT(last, first);
  EXPECT_GE(top1, 0.0f);

  auto enc = MotionEncoder::load(path, &error);
  ASSERT_TRUE(enc) << error;
  EXPECT_EQ(enc->config().features, 16);
  std::vector<Clip> clips = {data.clips[data.val[0].clip], data.clips[data.val[1].clip],
                             data.clips[data.val[0].clip]};
  std::vector<float> f;
  ASSERT_TRUE(enc->embed(clips, &f, &error)) << error;
  ASSERT_EQ(f.size(), 3u * 16);
  float same = 0, other = 0;
  for (int i = 0; i < 16; ++i) same += std::abs(f[i] - f[32 + i]), other += std::abs(f[i] - f[16 + i]);
  EXPECT_EQ(same, 0.0f);
  EXPECT_GT(other, 0.0f);

  Clip wrong = clips[0];
  wrong.skeleton.names.pop_back();
  wrong.skeleton.parents.pop_back();
  wrong.skeleton.offsets.pop_back();
  EXPECT_FALSE(enc->embed({wrong}, &f, &error));
  std::remove(path.c_str());
}

TEST(MotionEncoder, RefusesFilesThatAreNotAnEncoder) {
  std::string error;
  EXPECT_FALSE(MotionEncoder::load("/nonexistent/encoder.mofa", &error));
  EXPECT_NE(error.find("/nonexistent/encoder.mofa"), std::string::npos);
  const std::string path = temp_path("not-encoder.mofa");
  ModelFile file;
  file.config = {{"kind", "something else"}};
  ASSERT_TRUE(write_model_file(path, file, false, &error)) << error;
  EXPECT_FALSE(MotionEncoder::load(path, &error));
  EXPECT_NE(error.find("not a motion encoder"), std::string::npos) << error;
  std::remove(path.c_str());
}

}  // namespace
}  // namespace mofa
