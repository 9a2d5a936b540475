#pragma once
// Heap allocations counted by the replaced global operator new of
// counting_new.cpp (linked into the test binary by vdr_counting_new).

namespace vdr::test {

// Calls of operator new (any form that ends in the replaced one) so far.
long allocation_count();

// The allocations counted while a std::vector<double>(16) is made and freed:
// the vector object and its buffer, so at least 2 when the counter works.
long allocations_of_a_vector();

}  // namespace vdr::test
