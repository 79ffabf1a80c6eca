// Counts heap allocations (malloc calls, which every operator new makes) in this test binary
// so a test can prove that a code path allocates nothing:
//   const uint64_t before = allocation_count();  step();  EXPECT_EQ(allocation_count(), before);
// The mechanism (a wrapped malloc, weak operator new replacements) is in
// allocation_counter_support.cpp.
#pragma once

#include <cstdint>

namespace sea::device::testing {

uint64_t allocation_count();

}  // namespace sea::device::testing
