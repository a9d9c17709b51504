#include "common/heap_retention.h"

#include <mutex>
#if defined(__GLIBC__)
#include <malloc.h>
#endif

namespace tether::common {

void retainFreedHeap(std::size_t trim_bytes, std::size_t mmap_bytes) {
  static std::once_flag once;
  std::call_once(once, [&] {
#if defined(__GLIBC__)
    // Fixed values also stop glibc's own adjustment of both thresholds.
    mallopt(M_TRIM_THRESHOLD, static_cast<int>(trim_bytes));
    mallopt(M_MMAP_THRESHOLD, static_cast<int>(mmap_bytes));
#else
    (void)trim_bytes;
    (void)mmap_bytes;
#endif
  });
}

}  // namespace tether::common
