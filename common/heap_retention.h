#pragma once
// The image localizers allocate and free tens of megabytes per image (float copies, gradients,
// summed-area tables, score grids). glibc hands freed memory above a threshold back to the
// kernel at once, so every image faulted the same pages in again: on a virtual machine most of
// a localization's time went to page faults. retainFreedHeap() keeps freed memory in the
// process's heap instead (up to `trim_bytes` at its top; blocks up to `mmap_bytes` come from the
// heap, not their own mappings). Process-wide, once; nothing on other C libraries.

#include <cstddef>

namespace tether::common {

void retainFreedHeap(std::size_t trim_bytes = std::size_t{64} << 20,
                     std::size_t mmap_bytes = std::size_t{32} << 20);

}  // namespace tether::common
