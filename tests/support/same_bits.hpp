// SPDX-License-Identifier: MIT
#pragma once
// Bit-for-bit comparison of two vectors, for the tests that hold a batch kernel to the scalar code
// (core/bond_batch_test.cpp, core/integrate_batch_test.cpp).
#include <gtest/gtest.h>

#include <cstddef>

#include "dem/vec3.hpp"

namespace demcal::test {

inline void expect_same(const dem::Vec3& a, const dem::Vec3& b, const char* what, std::size_t copy) {
  EXPECT_EQ(a.x, b.x) << what << " x, copy " << copy;
  EXPECT_EQ(a.y, b.y) << what << " y, copy " << copy;
  EXPECT_EQ(a.z, b.z) << what << " z, copy " << copy;
}

}  // namespace demcal::test
