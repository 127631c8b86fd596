// libFuzzer target for the character importer (character/import_character.h):
// assimp's readers behind it and our conversion. The input's own magic picks
// the file extension (glTF binary, FBX, glTF text, else COLLADA), so
// mutations of either seed stay in their format's reader. A character that
// loads must keep the importer's promises (Character::valid).
#include <cstring>
#include <string>
#include <vector>

#include "character/import_character.h"
#include "fuzz_file.h"

using mofa_fuzz::check_at;

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  auto starts = [&](const char* magic) { return size >= std::strlen(magic) && !std::memcmp(data, magic, std::strlen(magic)); };
  const char* ext = starts("glTF") ? ".glb" : starts("Kaydara") ? ".fbx" : starts("{") ? ".gltf" : ".dae";
  const std::string& path = mofa_fuzz::write_input(data, size, ext);
  mofa::Character c;
  std::vector<std::string> warnings;
  std::string error;
  if (mofa::load_character(path, &c, &warnings, &error)) {
    std::string why;
    check(c.valid(&why));
  } else {
    mofa_fuzz::check_error(error, path);
  }
  return 0;
}
