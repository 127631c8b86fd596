// The model file (.mofa): our own versioned container for a trained model,
// independent of LibTorch's pickle format so that any build can check and
// read it. Holds the config JSON, the per-channel normalisation statistics
// and named tensors (f32, or f16 to halve the size). Byte layout:
// docs/file-formats.md, "Model file (.mofa)". No LibTorch here; moving
// tensors in and out of a torch::nn::Module is io/model_file_torch.h.
#pragma once

#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace mofa {

// Bump when the layout changes; keep reading every older version (each has a
// fixture under tests/data/models/).
constexpr uint32_t kModelFileVersion = 1;
// Hard limits a reader enforces before allocating anything.
constexpr int kModelFileMaxRank = 8;
constexpr size_t kModelFileMaxNameBytes = 1024;

enum class StorageDtype : uint8_t { kF32 = 0, kF16 = 1 };

struct NamedTensor {
  std::string name;                         // unique in the file, e.g. "lmrs.blocks.0.attn.in_proj_weight"
  std::vector<int64_t> shape;               // row-major; {} is a scalar
  StorageDtype dtype = StorageDtype::kF32;  // how it is (or was) stored
  std::vector<float> data;                  // always f32 in memory; product(shape) values
};

struct ModelFile {
  nlohmann::json config;
  std::vector<float> norm_mean, norm_std;  // same length (channels), may be empty
  std::vector<NamedTensor> tensors;

  // nullptr when no tensor has this name.
  const NamedTensor* find(const std::string& name) const;
};

// Writes atomically: a temporary file next to `path`, flushed and synced,
// then renamed over it, so a crash or a full disk never leaves a partial
// model under `path`. A tensor is stored as f16 when `fp16` is set or its
// dtype is kF16 (finite values beyond the f16 range are an error, not inf).
// False with *error naming the file for invalid contents (shape/data size
// mismatch, duplicate or empty names, mean/std length mismatch) or an I/O
// failure (including "disk full").
bool write_model_file(const std::string& path, const ModelFile& model, bool fp16, std::string* error);

// Reads and fully validates: magic, version, size, checksum, then every
// count and shape against the bytes that remain before allocating. False
// with *error naming the file for a missing, empty, truncated, corrupt,
// foreign or newer-version file; *model is then left cleared.
bool read_model_file(const std::string& path, ModelFile* model, std::string* error);

}  // namespace mofa
