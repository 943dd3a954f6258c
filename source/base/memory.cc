#include <crater/base/memory.h>

#include <cstdint>
#include <sys/mman.h>

namespace crater
{
  void
  advise_huge_pages(void *data, const std::size_t bytes)
  {
#ifdef MADV_HUGEPAGE
    constexpr std::uintptr_t huge  = 2 << 20;
    const std::uintptr_t     begin = reinterpret_cast<std::uintptr_t>(data);
    const std::uintptr_t     first = (begin + huge - 1) & ~(huge - 1);
    const std::uintptr_t     last  = (begin + bytes) & ~(huge - 1);
    if (last > first)
      madvise(reinterpret_cast<void *>(first), last - first, MADV_HUGEPAGE);
#else
    (void)data;
    (void)bytes;
#endif
  }
} // namespace crater
