#include "io/shipped_model.h"

namespace mofa {

// MOFA_SOURCE_DIR is a compile definition of mofa_core (CMakeLists.txt),
// which is why this is not in core/model/: that folder compiles into the
// torch object library, which does not get it.
std::string shipped_model_path() { return std::string(MOFA_SOURCE_DIR) + "/assets/models/mofa-cpu.mofa"; }

}  // namespace mofa
