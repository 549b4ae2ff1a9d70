#pragma once
// Test-only heap-allocation counter shared by every test program that checks a real-time path
// allocates nothing. Linking tests/support/allocation_counter.cpp interposes the C allocation
// functions (malloc, calloc, realloc and the aligned variants) for the whole test program;
// operator new (libstdc++) and Eigen's aligned allocator both end there, so both are counted.
// Under AddressSanitizer it counts through the sanitizer's allocation hook instead (see the .cpp).

namespace mavmpc::test {

/// Counts allocations from construction until count() or destruction.
class AllocationScope {
 public:
  AllocationScope();
  ~AllocationScope();
  AllocationScope(const AllocationScope&) = delete;
  AllocationScope& operator=(const AllocationScope&) = delete;
  /// Stops counting and returns the number of allocations seen.
  long count();
};

}  // namespace mavmpc::test
