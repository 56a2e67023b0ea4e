// tests/support/classify_bc0_reference.h
#pragma once
#include "ishape/label/classify_bc0.h"

namespace ishape::test {
// The same labels as classify_bc0, computed by an independent method (the oracle).
Bc0Classification classify_bc0_reference(const FlatDt3& dt, std::span<const TriangleId> bc);
}  // namespace ishape::test
