#pragma once
// Transparent huge pages for large arrays: a hint to the operating system, never a change of
// contents or results. The first write to fresh memory costs one page fault per 4 KiB page; on
// the project's shared VM a fault costs ≈ 14 µs (BENCHMARKS.md, "Removal"), so a 7 MB grid
// spends ≈ 25 ms in faults before its first use, an Exp I group of engine B ≈ 0.6 s. Backed by
// 2 MiB pages the same grid takes a handful of faults (and fewer TLB misses in the FFTs).

#include <cstddef>

namespace smoothsim::common {

/// Smallest array worth advising [bytes]: one huge page (2 MiB).
inline constexpr std::size_t kHugePageBytes = std::size_t{2} << 20;

/// Marks [data, data + bytes), rounded out to whole 4 KiB pages, for transparent huge pages
/// (Linux madvise(MADV_HUGEPAGE); nothing elsewhere, below kHugePageBytes, or when the kernel
/// refuses). Call it before the memory is first written: the kernel then backs every 2 MiB-
/// aligned range of the marked mapping with one huge page at its first fault. The memory must be
/// an allocation of the caller (the rounding stays within its pages).
void adviseHugePages(void* data, std::size_t bytes);

/// `bytes` bytes of memory aligned to 2 MiB and advised for huge pages when bytes ≥
/// kHugePageBytes (every whole huge page of it can then be one), else aligned to 64 bytes; not
/// initialised. nullptr if the allocation fails. Release with freeWithHugePages.
void* allocateWithHugePages(std::size_t bytes);
/// Releases memory of allocateWithHugePages (nullptr: nothing).
void freeWithHugePages(void* data);

/// Resizes the Eigen array `a` to rows × cols and, when that allocated new memory, advises it
/// (adviseHugePages) before anything writes it. Contents afterwards as after Eigen's resize:
/// unchanged if the size was the same, else unspecified.
template <class Array, class Index>
void resizeWithHugePages(Array& a, Index rows, Index cols) {
  if (a.rows() == rows && a.cols() == cols) return;
  const auto* before = a.data();
  const auto size = a.size();
  a.resize(rows, cols);
  if (a.data() != before || a.size() != size) {
    adviseHugePages(a.data(), sizeof(*a.data()) * static_cast<std::size_t>(a.size()));
  }
}

}  // namespace smoothsim::common
