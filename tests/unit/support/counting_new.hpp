#pragma once
// Heap allocations counted by the replaced global operator new of
// counting_new.cpp (linked into the test binary by vdr_counting_new).

namespace vdr::test {

// Calls of operator new (any form that ends in the replaced one) so far.
long allocation_count();

}  // namespace vdr::test
