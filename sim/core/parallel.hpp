#pragma once
#include <cstddef>

namespace jam {
// Below this many items a loop runs on one thread: starting a parallel region
// costs more than the work (single-particle tests, small scenes).
inline constexpr std::size_t kParallelMin = 1024;
}  // namespace jam
