#include "io/model_file_torch.h"

#include <gtest/gtest.h>
#include <torch/torch.h>
#include <unistd.h>

#include <filesystem>
#include <string>

namespace mofa {
namespace {

namespace fs = std::filesystem;

struct TinyNetImpl : torch::nn::Module {
  explicit TinyNetImpl(int64_t hidden = 8) {
    fc1 = register_module("fc1", torch::nn::Linear(3, hidden));
    norm = register_module("norm", torch::nn::LayerNorm(torch::nn::LayerNormOptions({hidden})));
    fc2 = register_module("fc2", torch::nn::Linear(hidden, 2));
    steps = register_buffer("steps", torch::zeros({1}, torch::kInt64));
  }
  torch::nn::Linear fc1{nullptr}, fc2{nullptr};
  torch::nn::LayerNorm norm{nullptr};
  torch::Tensor steps;
};
TORCH_MODULE(TinyNet);

class ModelFileTorchTest : public ::testing::Test {
 protected:
  void SetUp() override {
    torch::set_num_threads(1);
    path_ =
        (fs::temp_directory_path() / ("mofa_model_torch_" + std::to_string(::getpid()) + ".mofa")).string();
  }
  void TearDown() override { fs::remove(path_); }
  std::string path_;
};

TEST_F(ModelFileTorchTest, ModuleRoundTripF32IsExactAndF16Close) {
  torch::manual_seed(3);
  TinyNet a, b;
  a->steps.fill_(12345);
  const nlohmann::json config = {{"hidden", 8}};
  std::string error;
  ASSERT_TRUE(save_module(path_, *a, config, {0.5f, 1.0f}, {2.0f, 3.0f}, false, &error)) << error;
  ModelFile meta;
  ASSERT_TRUE(load_module(path_, *b, &meta, &error)) << error;
  EXPECT_EQ(meta.config, config);
  EXPECT_EQ(meta.norm_mean, (std::vector<float>{0.5f, 1.0f}));
  EXPECT_TRUE(meta.tensors.empty());
  const auto pa = a->named_parameters(), pb = b->named_parameters();
  ASSERT_EQ(pa.size(), 6u);  // fc1, norm, fc2: weight and bias each
  for (const auto& p : pa) EXPECT_TRUE(torch::equal(p.value(), pb[p.key()])) << p.key();
  EXPECT_EQ(b->steps.item<int64_t>(), 12345);
  EXPECT_EQ(b->steps.scalar_type(), torch::kInt64);
  const torch::Tensor x = torch::randn({4, 3});
  EXPECT_TRUE(torch::equal(a->fc2(a->norm(a->fc1(x))), b->fc2(b->norm(b->fc1(x)))));

  TinyNet c;
  ASSERT_TRUE(save_module(path_, *a, config, {}, {}, true, &error)) << error;
  ASSERT_TRUE(load_module(path_, *c, nullptr, &error)) << error;
  for (const auto& p : pa) {
    EXPECT_TRUE(torch::allclose(p.value(), c->named_parameters()[p.key()], 1e-3, 1e-6)) << p.key();
  }
}

TEST_F(ModelFileTorchTest, MismatchIsOneClearErrorAndLeavesTheModuleAlone) {
  TinyNet small(8), wide(16);
  std::string error;
  ASSERT_TRUE(save_module(path_, *small, {}, {}, {}, false, &error)) << error;
  const torch::Tensor before = wide->fc1->weight.clone();
  EXPECT_FALSE(load_module(path_, *wide, nullptr, &error));
  EXPECT_NE(error.find(path_), std::string::npos) << error;
  EXPECT_NE(error.find("tensor 'fc1.weight' is [8,3] in the file, the model expects [16,3]"),
            std::string::npos)
      << error;
  EXPECT_TRUE(torch::equal(before, wide->fc1->weight));

  std::vector<NamedTensor> tensors;
  tensors_from_module(*small, &tensors);
  tensors.erase(tensors.begin());  // drop fc1.weight
  tensors.push_back({"extra.bias", {2}, StorageDtype::kF32, {1, 2}});
  EXPECT_FALSE(load_module_tensors(tensors, *small, &error));
  EXPECT_NE(error.find("missing tensor 'fc1.weight' [8,3]"), std::string::npos) << error;
  EXPECT_NE(error.find("unexpected tensor 'extra.bias' [2]"), std::string::npos) << error;

  EXPECT_FALSE(load_module(path_ + ".missing", *small, nullptr, &error));
  EXPECT_NE(error.find(path_ + ".missing"), std::string::npos) << error;
}

}  // namespace
}  // namespace mofa
