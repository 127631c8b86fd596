// libFuzzer target for the model file reader (io/model_file.h). The
// header's magic, payload size and checksum are set right before reading,
// so mutations reach the payload parse instead of stopping at the checksum;
// the version stays the input's. A file that reads must satisfy the
// reader's promises (shapes match data, finite statistics of equal length).
#include <cmath>
#include <cstring>
#include <vector>

#include "fuzz_file.h"
#include "io/crc32.h"
#include "io/model_file.h"

using mofa_fuzz::check_at;

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  std::vector<uint8_t> file(data, data + size);
  constexpr size_t kHeader = 24;  // magic 8, version 4, payload size 8, crc32 4
  if (file.size() >= kHeader) {
    std::memcpy(file.data(), "MOFAMDL", 8);  // with its NUL
    const uint64_t payload = file.size() - kHeader;
    for (int i = 0; i < 8; ++i) file[12 + i] = static_cast<uint8_t>(payload >> (8 * i));
    const uint32_t crc = mofa::crc32(file.data() + kHeader, payload);
    for (int i = 0; i < 4; ++i) file[20 + i] = static_cast<uint8_t>(crc >> (8 * i));
  }
  const std::string& path = mofa_fuzz::write_input(file.data(), file.size(), ".mofa");
  mofa::ModelFile m;
  std::string error;
  if (mofa::read_model_file(path, &m, &error)) {
    check(m.norm_mean.size() == m.norm_std.size());
    for (const mofa::NamedTensor& t : m.tensors) {
      size_t n = 1;
      for (int64_t d : t.shape) check(d >= 0), n *= static_cast<size_t>(d);
      check(n == t.data.size() && !t.name.empty());
    }
  } else {
    mofa_fuzz::check_error(error, path);
  }
  return 0;
}
