#include "io/huge_page_resource.hpp"

#include <sys/mman.h>

#include <cstdint>
#include <new>

namespace cedplan::io::detail {

namespace {

std::size_t roundUp(std::size_t bytes, std::size_t unit) { return (bytes + unit - 1) / unit * unit; }

}  // namespace

void* HugePageResource::do_allocate(std::size_t bytes, std::size_t alignment) {
  if (bytes < kHugePage || alignment > kHugePage)
    return std::pmr::new_delete_resource()->allocate(bytes, alignment);
  const std::size_t size = roundUp(bytes, kHugePage);
  // Map one huge page more than needed and unmap the unaligned head and the tail.
  void* const mapped = mmap(nullptr, size + kHugePage, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
  if (mapped == MAP_FAILED) throw std::bad_alloc();
  const auto start = reinterpret_cast<std::uintptr_t>(mapped);
  const std::uintptr_t aligned = roundUp(start, kHugePage);
  if (aligned > start) munmap(mapped, aligned - start);
  const std::uintptr_t tail = aligned + size;
  const std::uintptr_t end = start + size + kHugePage;
  if (end > tail) munmap(reinterpret_cast<void*>(tail), end - tail);
  void* const block = reinterpret_cast<void*>(aligned);
  (void)madvise(block, size, MADV_HUGEPAGE);  // advice only: without THP the block is plain pages
  return block;
}

void HugePageResource::do_deallocate(void* block, std::size_t bytes, std::size_t alignment) {
  if (bytes < kHugePage || alignment > kHugePage) {
    std::pmr::new_delete_resource()->deallocate(block, bytes, alignment);
    return;
  }
  munmap(block, roundUp(bytes, kHugePage));
}

HugePageResource& hugePageResource() {
  static HugePageResource resource;
  return resource;
}

}  // namespace cedplan::io::detail
