// The firmware's heap guard: see heap_guard.hpp.
//
// Every allocator below goes to glibc through the __real_ symbols that
// -Wl,--wrap provides, so a call is counted exactly once whichever entry the
// program used. free() is not wrapped: releasing start-up memory is harmless.
#include "heap_guard.hpp"

#include <cstddef>
#include <cstdio>
#include <cstdlib>
#include <new>

#include <Eigen/Core>

#include "hal/panic.hpp"

extern "C" {
void* __real_malloc(size_t bytes);
void* __real_calloc(size_t count, size_t bytes);
void* __real_realloc(void* pointer, size_t bytes);
void* __real_aligned_alloc(size_t alignment, size_t bytes);
int __real_posix_memalign(void** pointer_out, size_t alignment, size_t bytes);
}

namespace fw {
namespace {

struct Guard {
    bool locked;
    HeapLockMode mode;
    uint64_t before_lock;
    uint64_t after_lock;
    uint64_t bytes_after_lock;
};

Guard g_guard{false, HeapLockMode::abort_on_allocation, 0, 0, 0};

// Called on every allocation, before it happens.
void note_allocation(const char* allocator, size_t bytes) {
    if (!g_guard.locked) {
        ++g_guard.before_lock;
        return;
    }
    ++g_guard.after_lock;
    g_guard.bytes_after_lock += bytes;
    if (g_guard.mode == HeapLockMode::abort_on_allocation) {
        char message[128];  // on the stack: snprintf into it does not allocate
        (void)std::snprintf(message, sizeof message, "heap allocation after init: %s of %lu bytes", allocator,
                            static_cast<unsigned long>(bytes));
        g_guard.locked = false;  // the panic path itself must be free to run
        hal::panic(message);
    }
}

void* checked(void* pointer) {
    if (pointer == nullptr) {
        hal::panic("out of memory in operator new");
    }
    return pointer;
}

void* aligned(size_t alignment, size_t bytes) {
    void* pointer = nullptr;
    if (__real_posix_memalign(&pointer, alignment < sizeof(void*) ? sizeof(void*) : alignment, bytes) != 0) {
        return nullptr;
    }
    return pointer;
}

}  // namespace

void heap_lock(HeapLockMode mode) {
    g_guard.mode = mode;
    g_guard.locked = true;
    Eigen::internal::set_is_malloc_allowed(false);
}

void heap_unlock() {
    g_guard.locked = false;
    Eigen::internal::set_is_malloc_allowed(true);
}

HeapStats heap_stats() {
    return HeapStats{g_guard.before_lock, g_guard.after_lock, g_guard.bytes_after_lock, g_guard.locked};
}

}  // namespace fw

extern "C" {

void* __wrap_malloc(size_t bytes) {
    fw::note_allocation("malloc", bytes);
    return __real_malloc(bytes);
}

void* __wrap_calloc(size_t count, size_t bytes) {
    fw::note_allocation("calloc", count * bytes);
    return __real_calloc(count, bytes);
}

void* __wrap_realloc(void* pointer, size_t bytes) {
    fw::note_allocation("realloc", bytes);
    return __real_realloc(pointer, bytes);
}

void* __wrap_aligned_alloc(size_t alignment, size_t bytes) {
    fw::note_allocation("aligned_alloc", bytes);
    return __real_aligned_alloc(alignment, bytes);
}

int __wrap_posix_memalign(void** pointer_out, size_t alignment, size_t bytes) {
    fw::note_allocation("posix_memalign", bytes);
    return __real_posix_memalign(pointer_out, alignment, bytes);
}

}  // extern "C"

// operator new from libstdc++.so would bypass --wrap (the wrap only rewrites
// references in our own objects), so the global operators are replaced too.
void* operator new(size_t bytes) {
    fw::note_allocation("operator new", bytes);
    return fw::checked(__real_malloc(bytes == 0 ? 1 : bytes));
}

void* operator new[](size_t bytes) {
    fw::note_allocation("operator new[]", bytes);
    return fw::checked(__real_malloc(bytes == 0 ? 1 : bytes));
}

void* operator new(size_t bytes, const std::nothrow_t&) noexcept {
    fw::note_allocation("operator new", bytes);
    return __real_malloc(bytes == 0 ? 1 : bytes);
}

void* operator new[](size_t bytes, const std::nothrow_t&) noexcept {
    fw::note_allocation("operator new[]", bytes);
    return __real_malloc(bytes == 0 ? 1 : bytes);
}

void* operator new(size_t bytes, std::align_val_t alignment) {
    fw::note_allocation("operator new (aligned)", bytes);
    return fw::checked(fw::aligned(static_cast<size_t>(alignment), bytes == 0 ? 1 : bytes));
}

void* operator new[](size_t bytes, std::align_val_t alignment) {
    fw::note_allocation("operator new[] (aligned)", bytes);
    return fw::checked(fw::aligned(static_cast<size_t>(alignment), bytes == 0 ? 1 : bytes));
}

void operator delete(void* pointer) noexcept { std::free(pointer); }
void operator delete[](void* pointer) noexcept { std::free(pointer); }
void operator delete(void* pointer, size_t) noexcept { std::free(pointer); }
void operator delete[](void* pointer, size_t) noexcept { std::free(pointer); }
void operator delete(void* pointer, std::align_val_t) noexcept { std::free(pointer); }
void operator delete[](void* pointer, std::align_val_t) noexcept { std::free(pointer); }
void operator delete(void* pointer, size_t, std::align_val_t) noexcept { std::free(pointer); }
void operator delete[](void* pointer, size_t, std::align_val_t) noexcept { std::free(pointer); }
