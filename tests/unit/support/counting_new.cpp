#include "counting_new.hpp"

#include <atomic>
#include <cstdlib>
#include <new>
#include <vector>

namespace {
std::atomic<long> g_allocations{0};
}  // namespace

void* operator new(std::size_t size) {
  ++g_allocations;
  if (void* block = std::malloc(size == 0 ? 1 : size)) return block;
  throw std::bad_alloc();
}
void operator delete(void* block) noexcept { std::free(block); }
void operator delete(void* block, std::size_t) noexcept { std::free(block); }

namespace vdr::test {
long allocation_count() { return g_allocations.load(); }

long allocations_of_a_vector() {
  const long before = allocation_count();
  // volatile: the compiler may not elide the new-expression of an object
  // whose address escapes.
  std::vector<double>* volatile block = new std::vector<double>(16);
  const long after = allocation_count();
  delete block;
  return after - before;
}
}  // namespace vdr::test
