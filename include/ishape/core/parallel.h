// include/ishape/core/parallel.h
#pragma once
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <cstddef>

namespace ishape {

// Runs f(i) for i in [0, n) on TBB's threads. For loops whose iterations write disjoint slots, so
// the result does not depend on the thread count or schedule (DESIGN.md contract 2).
template <class F>
void parallel_for_range(std::size_t n, F&& f) {
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, 4096),
                    [&](const tbb::blocked_range<std::size_t>& r) {
                      for (std::size_t i = r.begin(); i != r.end(); ++i) f(i);
                    });
}

}  // namespace ishape
