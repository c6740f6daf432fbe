// A tiny program linked with the firmware's heap guard (and its -Wl,--wrap
// flags), run by tests/system/heap_guard_test.cpp as a child process: a test
// binary cannot host the guard itself, since CppUTest replaces operator new.
//
//   heap_guard_probe MODE
//     before-lock     allocate before heap_lock(), none after: exits 0
//     malloc|calloc|realloc|aligned_alloc|posix_memalign|new|new-array
//                     that allocation after heap_lock(): must abort
//     eigen-fixed     fixed-size Eigen algebra after the lock: exits 0
//     eigen-dynamic   a dynamic-size Eigen matrix after the lock: must abort
//     count           count mode: three allocations after the lock, prints
//                     "after_lock=3" and exits 0
#include <cstdio>
#include <cstdlib>
#include <cstring>

#include <Eigen/Dense>

#include "heap_guard.hpp"

namespace {

void* volatile g_sink;  // keeps the allocations from being optimised away

int fixed_eigen() {
    Eigen::Matrix3f a = Eigen::Matrix3f::Identity() * 2.0f;
    const Eigen::Vector3f b(1.0f, 2.0f, 3.0f);
    const Eigen::Vector3f x = a.ldlt().solve(b);
    return x(2) > 1.4f && x(2) < 1.6f ? 0 : 3;
}

}  // namespace

int main(int argc, char** argv) {
    if (argc != 2) {
        std::fprintf(stderr, "usage: heap_guard_probe MODE\n");
        return 2;
    }
    const char* mode = argv[1];
    if (std::strcmp(mode, "before-lock") == 0) {
        void* p = std::malloc(64);
        g_sink = p;
        std::free(g_sink);
        int* q = new int(3);
        g_sink = q;
        delete static_cast<int*>(g_sink);
        fw::heap_lock(fw::HeapLockMode::abort_on_allocation);
        const fw::HeapStats stats = fw::heap_stats();
        std::printf("before_lock=%llu after_lock=%llu\n", static_cast<unsigned long long>(stats.allocations_before_lock),
                    static_cast<unsigned long long>(stats.allocations_after_lock));
        return stats.allocations_before_lock >= 2 && stats.allocations_after_lock == 0 ? 0 : 3;
    }
    if (std::strcmp(mode, "count") == 0) {
        fw::heap_lock(fw::HeapLockMode::count_allocations);
        for (int i = 0; i < 3; ++i) {
            void* p = std::malloc(16);
            g_sink = p;
            std::free(p);
        }
        const unsigned long long after = fw::heap_stats().allocations_after_lock;
        fw::heap_unlock();
        std::printf("after_lock=%llu\n", after);
        return 0;
    }
    // A block from before the lock, for realloc to grow (realloc of null would
    // be compiled into a plain malloc).
    void* early = std::malloc(16);
    g_sink = early;
    std::printf("locking\n");
    std::fflush(stdout);
    fw::heap_lock(fw::HeapLockMode::abort_on_allocation);
    if (std::strcmp(mode, "malloc") == 0) {
        g_sink = std::malloc(100);
    } else if (std::strcmp(mode, "calloc") == 0) {
        g_sink = std::calloc(4, 25);
    } else if (std::strcmp(mode, "realloc") == 0) {
        g_sink = std::realloc(early, 100);
    } else if (std::strcmp(mode, "aligned_alloc") == 0) {
        g_sink = aligned_alloc(64, 128);
    } else if (std::strcmp(mode, "posix_memalign") == 0) {
        void* p = nullptr;
        (void)posix_memalign(&p, 64, 128);
        g_sink = p;
    } else if (std::strcmp(mode, "new") == 0) {
        g_sink = new double(1.0);
    } else if (std::strcmp(mode, "new-array") == 0) {
        g_sink = new char[100];
    } else if (std::strcmp(mode, "eigen-fixed") == 0) {
        return fixed_eigen();
    } else if (std::strcmp(mode, "eigen-dynamic") == 0) {
        Eigen::MatrixXf m(8, 8);
        m.setZero();
        g_sink = m.data();
    } else {
        fw::heap_unlock();
        std::fprintf(stderr, "heap_guard_probe: unknown mode %s\n", mode);
        return 2;
    }
    fw::heap_unlock();
    std::printf("allocation was not trapped\n");
    return 4;
}
