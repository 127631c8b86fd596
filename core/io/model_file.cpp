// Model file reader and writer. Sections:
//   1. little-endian encoding and CRC-32
//   2. writer (validate, encode, write_file_atomic: temp + fsync + rename)
//   3. reader (header checks, then a bounds-checked payload parse)
#include "io/model_file.h"

#include "io/crc32.h"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <limits>
#include <memory>
#include <unordered_set>

#include "io/file_io.h"
#include "io/half.h"

namespace mofa {
namespace {

// ---------------------------------------------------------------------------
// 1. Encoding

constexpr char kMagic[8] = {'M', 'O', 'F', 'A', 'M', 'D', 'L', '\0'};
constexpr size_t kHeaderSize = 8 + 4 + 8 + 4;  // magic, version, payload size, crc32

// Tensor names go into error messages, one line each: no control bytes.
bool printable(const std::string& name) {
  return std::none_of(name.begin(), name.end(), [](char c) { return static_cast<unsigned char>(c) < 0x20 || c == 0x7f; });
}
// Smallest tensor record: name length, a 1-byte name, dtype, rank.
constexpr size_t kMinTensorRecord = 2 + 1 + 1 + 1;

class Encoder {
 public:
  void u8(uint8_t v) { out_.push_back(static_cast<char>(v)); }
  void u16(uint16_t v) { le(v, 2); }
  void u32(uint32_t v) { le(v, 4); }
  void u64(uint64_t v) { le(v, 8); }
  void f32(float f) {
    uint32_t x;
    std::memcpy(&x, &f, 4);
    u32(x);
  }
  void bytes(const std::string& s) { out_ += s; }
  std::string& data() { return out_; }

 private:
  void le(uint64_t v, int n) {
    for (int i = 0; i < n; ++i) out_.push_back(static_cast<char>((v >> (8 * i)) & 0xff));
  }
  std::string out_;
};

uint64_t load_le(const unsigned char* p, int n) {
  uint64_t v = 0;
  for (int i = 0; i < n; ++i) v |= static_cast<uint64_t>(p[i]) << (8 * i);
  return v;
}

// Reads from [p, end); every read checks the remaining size first and a
// failure records what was being read and where, for the error message.
class Decoder {
 public:
  Decoder(const unsigned char* begin, size_t n) : begin_(begin), p_(begin), end_(begin + n) {}
  bool ok() const { return what_.empty(); }
  const std::string& what() const { return what_; }
  size_t offset() const { return kHeaderSize + static_cast<size_t>(p_ - begin_); }
  size_t remaining() const { return static_cast<size_t>(end_ - p_); }
  bool at_end() const { return p_ == end_; }

  void fail(const std::string& what) {
    if (ok()) what_ = what + " at byte " + std::to_string(offset());
  }
  uint64_t uint(int n, const char* what) {
    if (!ok()) return 0;
    if (remaining() < static_cast<size_t>(n)) {
      fail(std::string("truncated ") + what);
      return 0;
    }
    const uint64_t v = load_le(p_, n);
    p_ += n;
    return v;
  }
  const unsigned char* take(size_t n, const char* what) {
    if (!ok()) return nullptr;
    if (remaining() < n) {
      fail(std::string("truncated ") + what);
      return nullptr;
    }
    const unsigned char* at = p_;
    p_ += n;
    return at;
  }

 private:
  const unsigned char* begin_;
  const unsigned char* p_;
  const unsigned char* end_;
  std::string what_;
};

std::string shape_string(const std::vector<int64_t>& shape) {
  std::string s = "[";
  for (size_t i = 0; i < shape.size(); ++i) s += (i ? "," : "") + std::to_string(shape[i]);
  return s + "]";
}

// product(shape) when every dim is >= 0 and it fits in `limit`, else -1.
int64_t checked_numel(const std::vector<int64_t>& shape, uint64_t limit) {
  uint64_t n = 1;
  for (int64_t d : shape) {
    if (d < 0) return -1;
    if (d != 0 && n > limit / static_cast<uint64_t>(d)) return -1;
    n *= static_cast<uint64_t>(d);
  }
  return n <= limit ? static_cast<int64_t>(n) : -1;
}

// ---------------------------------------------------------------------------
// 2. Writer

bool validate(const ModelFile& m, std::string* why) {
  if (m.norm_mean.size() != m.norm_std.size()) {
    *why = "norm_mean has " + std::to_string(m.norm_mean.size()) + " values, norm_std " +
           std::to_string(m.norm_std.size());
    return false;
  }
  if (m.norm_mean.size() > std::numeric_limits<uint32_t>::max() ||
      m.tensors.size() > std::numeric_limits<uint32_t>::max()) {
    *why = "too many values";
    return false;
  }
  std::unordered_set<std::string> names;
  for (const NamedTensor& t : m.tensors) {
    if (t.name.empty() || t.name.size() > kModelFileMaxNameBytes || !printable(t.name)) {
      *why = "tensor name '" + (printable(t.name) ? t.name : "(control bytes)") + "' must have 1 to " +
             std::to_string(kModelFileMaxNameBytes) + " bytes, none of them a control byte";
      return false;
    }
    if (!names.insert(t.name).second) {
      *why = "duplicate tensor name '" + t.name + "'";
      return false;
    }
    if (t.shape.size() > static_cast<size_t>(kModelFileMaxRank)) {
      *why = "tensor '" + t.name + "' has rank " + std::to_string(t.shape.size()) + ", at most " +
             std::to_string(kModelFileMaxRank);
      return false;
    }
    const int64_t numel = checked_numel(t.shape, std::numeric_limits<uint64_t>::max() / 4);
    if (numel < 0 || static_cast<uint64_t>(numel) != t.data.size()) {
      *why = "tensor '" + t.name + "' has shape " + shape_string(t.shape) + " but " +
             std::to_string(t.data.size()) + " values";
      return false;
    }
  }
  return true;
}

bool encode(const ModelFile& m, bool fp16, std::string* payload, std::string* why) {
  Encoder e;
  const std::string config = m.config.dump();  // may throw on invalid UTF-8; caught by the caller
  if (config.size() > std::numeric_limits<uint32_t>::max()) {
    *why = "config too large";
    return false;
  }
  e.u32(static_cast<uint32_t>(config.size()));
  e.bytes(config);
  e.u32(static_cast<uint32_t>(m.norm_mean.size()));
  for (float v : m.norm_mean) e.f32(v);
  for (float v : m.norm_std) e.f32(v);
  e.u32(static_cast<uint32_t>(m.tensors.size()));
  for (const NamedTensor& t : m.tensors) {
    const bool half = fp16 || t.dtype == StorageDtype::kF16;
    e.u16(static_cast<uint16_t>(t.name.size()));
    e.bytes(t.name);
    e.u8(static_cast<uint8_t>(half ? StorageDtype::kF16 : StorageDtype::kF32));
    e.u8(static_cast<uint8_t>(t.shape.size()));
    for (int64_t d : t.shape) e.u64(static_cast<uint64_t>(d));
    for (float v : t.data) {
      if (!half) {
        e.f32(v);
        continue;
      }
      const uint16_t h = f16_from_f32(v);
      if (std::isfinite(v) && (h & 0x7c00u) == 0x7c00u) {
        *why = "tensor '" + t.name + "' has value " + std::to_string(v) + ", outside the f16 range";
        return false;
      }
      e.u16(h);
    }
  }
  *payload = std::move(e.data());
  return true;
}

// ---------------------------------------------------------------------------
// 3. Reader

bool read_bytes(const std::string& path, std::vector<unsigned char>* out, std::string* error) {
  std::unique_ptr<FILE, int (*)(FILE*)> f(std::fopen(path.c_str(), "rb"), &std::fclose);
  if (!f) {
    *error = path + ": cannot open: " + std::strerror(errno);
    return false;
  }
  std::error_code ec;
  const uintmax_t size = std::filesystem::file_size(path, ec);
  if (ec) {
    *error = path + ": cannot read: " + ec.message();
    return false;
  }
  out->resize(static_cast<size_t>(size));
  if (size > 0 && std::fread(out->data(), 1, out->size(), f.get()) != out->size()) {
    const std::string why = std::ferror(f.get()) ? std::strerror(errno) : "file shrank while reading";
    *error = path + ": cannot read: " + why;
    return false;
  }
  return true;
}

bool parse_payload(Decoder& d, ModelFile* m) {
  const uint64_t config_size = d.uint(4, "config size");
  const unsigned char* config = d.take(config_size, "config");
  if (!d.ok()) return false;
  m->config = nlohmann::json::parse(config, config + config_size, nullptr, /*allow_exceptions=*/false);
  if (m->config.is_discarded()) {
    m->config = nullptr;
    d.fail("config is not valid JSON");
    return false;
  }

  const uint64_t channels = d.uint(4, "channel count");
  if (d.ok() && channels > d.remaining() / 8) {
    d.fail("channel count " + std::to_string(channels) + " too large");
  }
  const unsigned char* stats = d.take(channels * 8, "normalisation statistics");
  if (!d.ok()) return false;
  m->norm_mean.resize(channels);
  m->norm_std.resize(channels);
  for (uint64_t c = 0; c < channels; ++c) {
    const uint32_t a = static_cast<uint32_t>(load_le(stats + 4 * c, 4));
    const uint32_t b = static_cast<uint32_t>(load_le(stats + 4 * (channels + c), 4));
    std::memcpy(&m->norm_mean[c], &a, 4);
    std::memcpy(&m->norm_std[c], &b, 4);
  }

  const uint64_t count = d.uint(4, "tensor count");
  if (d.ok() && count > d.remaining() / kMinTensorRecord) {
    d.fail("tensor count " + std::to_string(count) + " too large for the remaining " +
           std::to_string(d.remaining()) + " bytes");
  }
  if (!d.ok()) return false;
  m->tensors.reserve(count);
  std::unordered_set<std::string> names;
  for (uint64_t i = 0; i < count; ++i) {
    NamedTensor t;
    const uint64_t name_size = d.uint(2, "tensor name size");
    if (d.ok() && (name_size == 0 || name_size > kModelFileMaxNameBytes)) {
      d.fail("tensor " + std::to_string(i) + " name size " + std::to_string(name_size));
    }
    const unsigned char* name = d.take(name_size, "tensor name");
    if (!d.ok()) return false;
    t.name.assign(reinterpret_cast<const char*>(name), name_size);
    if (!printable(t.name)) {
      d.fail("tensor " + std::to_string(i) + " name has a control byte");
      return false;
    }
    if (!names.insert(t.name).second) d.fail("duplicate tensor '" + t.name + "'");
    const uint64_t dtype = d.uint(1, "tensor dtype");
    const uint64_t rank = d.uint(1, "tensor rank");
    if (d.ok() && dtype > 1) d.fail("tensor '" + t.name + "' dtype " + std::to_string(dtype) + " unknown");
    if (d.ok() && rank > static_cast<uint64_t>(kModelFileMaxRank)) {
      d.fail("tensor '" + t.name + "' rank " + std::to_string(rank));
    }
    for (uint64_t r = 0; d.ok() && r < rank; ++r) {
      t.shape.push_back(static_cast<int64_t>(d.uint(8, "tensor shape")));
    }
    if (!d.ok()) return false;
    t.dtype = dtype == 1 ? StorageDtype::kF16 : StorageDtype::kF32;
    const size_t elem = t.dtype == StorageDtype::kF16 ? 2 : 4;
    const int64_t numel = checked_numel(t.shape, d.remaining() / elem);
    if (numel < 0) {
      d.fail("tensor '" + t.name + "' shape " + shape_string(t.shape) + " does not fit the remaining " +
             std::to_string(d.remaining()) + " bytes");
      return false;
    }
    const unsigned char* data = d.take(static_cast<size_t>(numel) * elem, "tensor data");
    if (!d.ok()) return false;
    t.data.resize(static_cast<size_t>(numel));
    for (int64_t k = 0; k < numel; ++k) {
      if (elem == 2) {
        t.data[k] = f32_from_f16(static_cast<uint16_t>(load_le(data + 2 * k, 2)));
      } else {
        const uint32_t x = static_cast<uint32_t>(load_le(data + 4 * k, 4));
        std::memcpy(&t.data[k], &x, 4);
      }
    }
    m->tensors.push_back(std::move(t));
  }
  if (!d.at_end()) d.fail(std::to_string(d.remaining()) + " unexpected trailing bytes");
  return d.ok();
}

}  // namespace

const NamedTensor* ModelFile::find(const std::string& name) const {
  for (const NamedTensor& t : tensors) {
    if (t.name == name) return &t;
  }
  return nullptr;
}

bool write_model_file(const std::string& path, const ModelFile& model, bool fp16, std::string* error) {
  std::string why, payload;
  try {
    if (!validate(model, &why) || !encode(model, fp16, &payload, &why)) {
      *error = path + ": cannot write model: " + why;
      return false;
    }
  } catch (const std::exception& e) {  // json dump of invalid UTF-8, bad_alloc
    *error = path + ": cannot write model: " + e.what();
    return false;
  }
  Encoder h;
  h.bytes(std::string(kMagic, sizeof kMagic));
  h.u32(kModelFileVersion);
  h.u64(payload.size());
  h.u32(crc32(reinterpret_cast<const uint8_t*>(payload.data()), payload.size()));

  std::string bytes = h.data();
  bytes += payload;
  return write_file_atomic(path, bytes, error);
}

bool read_model_file(const std::string& path, ModelFile* model, std::string* error) {
  *model = ModelFile();
  std::vector<unsigned char> file;
  try {
    if (!read_bytes(path, &file, error)) return false;
    if (file.empty()) {
      *error = path + ": empty file, not a model";
      return false;
    }
    if (std::memcmp(file.data(), kMagic, std::min(file.size(), sizeof kMagic)) != 0) {
      *error = path + ": not a MoFA model file (bad magic)";
      return false;
    }
    if (file.size() < kHeaderSize) {
      *error = path + ": truncated: " + std::to_string(file.size()) + " bytes, the header alone is " +
               std::to_string(kHeaderSize);
      return false;
    }
    const uint32_t version = static_cast<uint32_t>(load_le(file.data() + 8, 4));
    const uint64_t size = load_le(file.data() + 12, 8);
    const uint32_t crc = static_cast<uint32_t>(load_le(file.data() + 20, 4));
    if (version != kModelFileVersion) {
      *error = path + ": model format version " + std::to_string(version) +
               (version > kModelFileVersion ? " is newer than this build reads (" : " is not supported (") +
               std::to_string(kModelFileVersion) + ")";
      return false;
    }
    if (size != file.size() - kHeaderSize) {
      *error = path + ": truncated or corrupt: header says " + std::to_string(size) +
               " payload bytes, file has " + std::to_string(file.size() - kHeaderSize);
      return false;
    }
    if (crc32(file.data() + kHeaderSize, size) != crc) {
      *error = path + ": corrupt: checksum mismatch";
      return false;
    }
    Decoder d(file.data() + kHeaderSize, size);
    if (!parse_payload(d, model)) {
      *model = ModelFile();
      *error = path + ": corrupt: " + d.what();
      return false;
    }
  } catch (const std::exception& e) {  // bad_alloc on a huge but valid file
    *model = ModelFile();
    *error = path + ": cannot read model: " + e.what();
    return false;
  }
  return true;
}

}  // namespace mofa
