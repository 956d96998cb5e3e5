#pragma once
#include <cstddef>
#include <vector>

namespace jam {
// Below this many items a loop runs on one thread: starting a parallel region
// costs more than the work (single-particle tests, small scenes).
inline constexpr std::size_t kParallelMin = 1024;

// a = m copies of value, written by all threads (assign writes them on one). A vector kept
// from an earlier rebuild has the capacity already, so nothing is allocated or faulted in.
template <class T>
void parallel_fill(std::vector<T>& a, std::size_t m, const T& value) {
  a.resize(m);
  T* const out = a.data();
#pragma omp parallel for schedule(static) if (m >= kParallelMin)
  for (std::size_t k = 0; k < m; ++k) out[k] = value;
}
// a[k] = a[order[k]] for every k of order (which may drop rows), on all threads.
template <class T>
void gather_rows(std::vector<T>& a, const std::vector<std::size_t>& order) {
  std::vector<T> out(order.size());
  const std::size_t m = order.size();
#pragma omp parallel for schedule(static) if (m >= kParallelMin)
  for (std::size_t k = 0; k < m; ++k) out[k] = a[order[k]];
  a.swap(out);
}
}  // namespace jam
