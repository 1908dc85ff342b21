// Big arrays: aligned allocation, with huge pages advised for the large ones.
#include "memory.hpp"

#include <cstdlib>
#include <new>

#include <sys/mman.h>

namespace raypack::detail {

void* allocate_big(std::size_t bytes) {
  const bool huge = bytes >= kHugePage;
  const std::size_t align = huge ? kHugePage : 64;
  if (bytes > std::size_t(-1) - align) throw std::bad_alloc();
  const std::size_t size = bytes == 0 ? align : (bytes + align - 1) / align * align;
  void* p = std::aligned_alloc(align, size);
  if (p == nullptr) throw std::bad_alloc();
  // Advice only: where the kernel has no transparent huge pages this fails
  // and the block stays on small pages.
  if (huge) (void)madvise(p, size, MADV_HUGEPAGE);
  return p;
}

void free_big(void* p) noexcept { std::free(p); }

}  // namespace raypack::detail
