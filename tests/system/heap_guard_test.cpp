// The firmware's heap guard, run in a child process (the probe is linked with
// heap_guard.cpp and the --wrap flags exactly as b21r-fw is).
#include <CppUTest/TestHarness.h>

#include <csignal>
#include <string>

#include "support/run_command.hpp"

namespace {
support::CommandResult probe(const char* mode) {
    return support::run_command({support::test_bin_path("heap_guard_probe"), mode});
}

void check_trapped(const char* mode, const char* allocator) {
    const support::CommandResult r = probe(mode);
    CHECK_FALSE_TEXT(r.exited, (std::string(mode) + ": probe exited instead of aborting: " + r.out).c_str());
    LONGS_EQUAL(SIGABRT, r.signal_number);
    STRCMP_CONTAINS("locking", r.out.c_str());  // it got as far as the lock
    STRCMP_CONTAINS("panic: heap allocation after init", r.err.c_str());
    STRCMP_CONTAINS(allocator, r.err.c_str());
}
}  // namespace

TEST_GROUP(HeapGuard){};

TEST(HeapGuard, AllowsAndCountsAllocationsBeforeTheLock) {
    const support::CommandResult r = probe("before-lock");
    CHECK_TRUE_TEXT(r.exited && r.exit_code == 0, r.err.c_str());
    STRCMP_CONTAINS("after_lock=0", r.out.c_str());
}

TEST(HeapGuard, AbortsOnMallocAfterTheLock) { check_trapped("malloc", "malloc of 100 bytes"); }
TEST(HeapGuard, AbortsOnCallocAfterTheLock) { check_trapped("calloc", "calloc of 100 bytes"); }
TEST(HeapGuard, AbortsOnReallocAfterTheLock) { check_trapped("realloc", "realloc of 100 bytes"); }
TEST(HeapGuard, AbortsOnAlignedAllocAfterTheLock) { check_trapped("aligned_alloc", "aligned_alloc of 128 bytes"); }
TEST(HeapGuard, AbortsOnPosixMemalignAfterTheLock) { check_trapped("posix_memalign", "posix_memalign of 128 bytes"); }
TEST(HeapGuard, AbortsOnOperatorNewAfterTheLock) { check_trapped("new", "operator new of 8 bytes"); }
TEST(HeapGuard, AbortsOnArrayNewAfterTheLock) { check_trapped("new-array", "operator new[] of 100 bytes"); }

TEST(HeapGuard, LetsFixedSizeEigenRunAfterTheLock) {
    const support::CommandResult r = probe("eigen-fixed");
    CHECK_TRUE_TEXT(r.exited && r.exit_code == 0, r.err.c_str());
}

TEST(HeapGuard, StopsADynamicSizeEigenMatrixAfterTheLock) {
    const support::CommandResult r = probe("eigen-dynamic");
    CHECK_FALSE(r.exited);
    LONGS_EQUAL(SIGABRT, r.signal_number);
}

TEST(HeapGuard, CountsInsteadOfAbortingInCountMode) {
    const support::CommandResult r = probe("count");
    CHECK_TRUE_TEXT(r.exited && r.exit_code == 0, r.err.c_str());
    STRCMP_CONTAINS("after_lock=3", r.out.c_str());
}
