// include/ishape/core/bc0_kind.h
#pragma once

namespace ishape {

// Which definition of BC0 (ALGORITHMS.md §3.2): the order-free local closure (default, the one
// that tiles) or the thesis' greedy Algorithm 1 / 2 (the one-tile reference). In 2D they are equal.
enum class Bc0Kind { local, greedy };

}  // namespace ishape
