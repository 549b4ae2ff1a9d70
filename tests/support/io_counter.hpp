#pragma once
// Test-only I/O counter: linking tests/support/io_counter.cpp interposes the C library's output,
// input and file-opening entry points (write, read, open, fopen, fwrite, fputs, puts, printf and
// friends; std::cout and std::ofstream end in them too) for the whole test program and counts
// the calls made while an IoScope is open. Calls are forwarded to the real functions.

namespace mavmpc::test {

/// Counts I/O calls from construction until count() or destruction.
class IoScope {
 public:
  IoScope();
  ~IoScope();
  IoScope(const IoScope&) = delete;
  IoScope& operator=(const IoScope&) = delete;
  /// Stops counting and returns the number of I/O calls seen.
  long count();
};

}  // namespace mavmpc::test
