#include "model/allocator.h"

#include <malloc.h>

namespace mofa {

void tune_allocator() {
  mallopt(M_MMAP_THRESHOLD, 256 << 20);  // blocks below 256 MB come from the heap, reused
  mallopt(M_TRIM_THRESHOLD, 1 << 30);    // and the heap keeps up to 1 GB free at its top
}

}  // namespace mofa
