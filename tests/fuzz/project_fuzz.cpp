// libFuzzer target for the project reader (document/project_file.h): any
// bytes give a document that passes validate_document, or an error naming
// the file; never a crash, hang or huge allocation. A document that reads
// is written and read again and must come back equal.
#include <cmath>

#include "document/project_file.h"
#include "fuzz_file.h"

using mofa_fuzz::check_at;

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string& path = mofa_fuzz::write_input(data, size, ".json");
  mofa::DocumentData d;
  std::string error, why;
  std::vector<std::string> warnings;
  if (!mofa::load_project(path, &d, &error, &warnings)) {
    mofa_fuzz::check_error(error, path);
    return 0;
  }
  check(mofa::validate_document(d, &why));
  const std::string again = path + ".again.json";
  check(mofa::save_project(again, d, &error));
  mofa::DocumentData back;
  std::vector<std::string> w2;
  check(mofa::load_project(again, &back, &error, &w2));
  check(back.keys.size() == d.keys.size());
  for (size_t i = 0; i < d.keys.size(); ++i) {
    check(back.keys[i].frame == d.keys[i].frame && back.keys[i].has_root == d.keys[i].has_root);
    // Rotations are normalised on reading, which may move the last bit.
    check(back.keys[i].local_rotations.size() == d.keys[i].local_rotations.size());
    for (size_t r = 0; r < d.keys[i].local_rotations.size(); ++r) {
      const mofa::Quat a = back.keys[i].local_rotations[r], b = d.keys[i].local_rotations[r];
      check(std::fabs(a.w - b.w) + std::fabs(a.x - b.x) + std::fabs(a.y - b.y) + std::fabs(a.z - b.z) < 1e-5f);
    }
    check(!d.keys[i].has_root || back.keys[i].root_position == d.keys[i].root_position);
  }
  check(back.path == d.path);
  check(back.settings == d.settings);
  return 0;
}
