// Process-wide settings for tensor work, called first thing by each of our
// programs' main(); commands that want other thread counts (mofa train
// --threads) set theirs afterwards.
//
// malloc: glibc serves blocks above its mmap threshold (128 KB, raised only
// as far as the largest block freed so far) with fresh mmap'd pages and
// returns freed heap tops past the trim threshold to the kernel, so every
// LibTorch op on a batched tensor page-faulted and zeroed new memory:
// measured here, a 600-frame sample (7 windows in one batch) took 2.09 s
// with glibc's defaults and 0.64 s with these, and training (`mofa bench
// train --nproc 2 --bf16`) went from 233 to 281 samples/s. The cost: freed
// memory stays with the process for reuse.
//
// Threads: one LibTorch intra-op thread. At our sizes splitting each op
// between two threads is slower (a 120-frame clip: 0.100 s on one, 0.196 s
// on two); more cores are used by running whole forward passes side by side
// (MotionGenerator::set_workers, mofa train --nproc).
#pragma once

namespace mofa {

void setup_runtime();

}  // namespace mofa
