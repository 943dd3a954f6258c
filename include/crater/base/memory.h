#ifndef crater_base_memory_h
#define crater_base_memory_h

#include <cstddef>
#include <vector>

namespace crater
{
  /**
   * Ask the kernel for transparent huge pages (2 MB) on the whole pages of
   * [data, data + bytes) (madvise; a no-op where it is unavailable). Called
   * on a large array's reserved room before it is first written, so that
   * the pair loops' scattered reads of 10^6 particles miss the TLB less.
   */
  void
  advise_huge_pages(void *data, std::size_t bytes);

  /** Reserve room for @p n entries of @p array and advise huge pages on it
   * (only worth it for arrays of megabytes). */
  template <typename T, typename A>
  void
  reserve_huge(std::vector<T, A> &array, const std::size_t n)
  {
    array.reserve(n);
    advise_huge_pages(array.data(), array.capacity() * sizeof(T));
  }
} // namespace crater

#endif
