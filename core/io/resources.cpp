#include "io/resources.h"

#include <cstdlib>

namespace mofa {

// MOFA_SOURCE_DIR is a compile definition of mofa_core (CMakeLists.txt),
// which is why this is not in core/model/: that folder compiles into the
// torch object library, which does not get it.
std::string resource_path(const std::string& relative) {
  const char* dir = std::getenv("MOFA_RESOURCE_DIR");
  return std::string(dir && *dir ? dir : MOFA_SOURCE_DIR) + "/" + relative;
}

std::string shipped_model_path() { return resource_path("assets/models/mofa-cpu.mofa"); }
std::string live_model_path() { return resource_path("assets/models/mofa-live.mofa"); }
std::string default_model_path(bool live) { return live ? live_model_path() : shipped_model_path(); }
std::string shipped_encoder_path() { return resource_path("assets/models/motion-encoder.mofa"); }

}  // namespace mofa
