// Internal (in the public headers because the classes there hold such
// vectors): a std::allocator for large arrays, the samples of the volume
// models, the ray casters' min-max structures and iso-surface meshes. First
// touch of fresh memory costs a page fault per 4 KiB page, and on the virtual
// machines measured here (docs/volume.md, "Building a ray caster") that is
// about 9 µs per page: 0.29 s for 134 MB, more than filling it. Blocks of
// 2 MiB and more are therefore aligned to 2 MiB and marked MADV_HUGEPAGE, so
// that a kernel whose transparent huge pages are in "madvise" mode (Debian's
// default) backs them with 2 MiB pages: one fault per 2 MiB (0.012 s for the
// same 134 MB). Where the kernel does not, or is not Linux, this is an
// ordinary allocation.
#pragma once
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <new>
#include <vector>

#if defined(__linux__)
#include <sys/mman.h>
#endif

namespace surfvol::detail {

inline constexpr std::size_t kHugePage = std::size_t(2) << 20;

template <class T>
struct HugePageAllocator {
  using value_type = T;

  HugePageAllocator() = default;
  template <class U>
  HugePageAllocator(const HugePageAllocator<U>&) {}

  T* allocate(std::size_t n) {
    // Room for the rounding below too (and GCC then knows the size fits an object).
    if (n > (std::size_t(PTRDIFF_MAX) - kHugePage) / sizeof(T)) throw std::bad_array_new_length();
    const std::size_t bytes = n * sizeof(T);
    if (!huge(n)) return static_cast<T*>(::operator new(bytes));
    // aligned_alloc wants a multiple of the alignment.
    const std::size_t rounded = (bytes + kHugePage - 1) / kHugePage * kHugePage;
    void* p = std::aligned_alloc(kHugePage, rounded);
    if (!p) throw std::bad_alloc();
#if defined(__linux__)
    madvise(p, rounded, MADV_HUGEPAGE);  // a hint: failure leaves ordinary pages
#endif
    return static_cast<T*>(p);
  }

  void deallocate(T* p, std::size_t n) {
    if (!huge(n)) ::operator delete(p);
    else std::free(p);
  }

  template <class U>
  bool operator==(const HugePageAllocator<U>&) const {
    return true;
  }

 private:
  // Whether n elements get the huge-page path (allocate and deallocate must agree).
  static bool huge(std::size_t n) { return n * sizeof(T) >= kHugePage; }
};

template <class T>
using HugePageVector = std::vector<T, HugePageAllocator<T>>;

}  // namespace surfvol::detail
