#pragma once
// The upstream of large arenas (YamlStorage): blocks of 2 MiB and more are mapped 2 MiB-aligned
// and advised as transparent huge pages (madvise(MADV_HUGEPAGE); this system's THP mode is
// "madvise"), so that filling a 30 MB tree takes ~15 page faults instead of ~7,500 (a fault
// costs microseconds in a VM). Smaller blocks come from operator new.
#include <cstddef>
#include <memory_resource>

namespace cedplan::io::detail {

class HugePageResource final : public std::pmr::memory_resource {
 public:
  static constexpr std::size_t kHugePage = std::size_t{2} << 20;

 private:
  void* do_allocate(std::size_t bytes, std::size_t alignment) override;
  void do_deallocate(void* block, std::size_t bytes, std::size_t alignment) override;
  [[nodiscard]] bool do_is_equal(const std::pmr::memory_resource& other) const noexcept override {
    return this == &other;
  }
};

// The process's one instance (stateless).
[[nodiscard]] HugePageResource& hugePageResource();

}  // namespace cedplan::io::detail
