#include "model/runtime.h"

#include <ATen/Parallel.h>
#include <malloc.h>

namespace mofa {

void setup_runtime() {
  mallopt(M_MMAP_THRESHOLD, 256 << 20);  // blocks below 256 MB come from the heap, reused
  mallopt(M_TRIM_THRESHOLD, 1 << 30);    // and the heap keeps up to 1 GB free at its top
  at::set_num_threads(1);
}

}  // namespace mofa
