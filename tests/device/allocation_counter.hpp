// Counts calls to the global operator new in this test binary (allocation_counter_support.cpp replaces it),
// so a test can prove that a code path allocates nothing:
//   const uint64_t before = allocation_count();  step();  EXPECT_EQ(allocation_count(), before);
// Only one file per binary may replace operator new: use this one rather than another replacement.
#pragma once

#include <cstdint>

namespace sea::device::testing {

uint64_t allocation_count();

}  // namespace sea::device::testing
