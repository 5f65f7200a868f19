#include "AllocHook.h"

#include <malloc.h>

#include <atomic>

// glibc's real allocator entry points; defining malloc & co. here interposes them for the whole process.
extern "C" {
void* __libc_malloc(size_t);
void* __libc_calloc(size_t, size_t);
void* __libc_realloc(void*, size_t);
void __libc_free(void*);
}

namespace {
std::atomic<bool> g_on{false};
long long g_allocs = 0, g_frees = 0, g_bytes = 0, g_live = 0, g_peak = 0;

[[maybe_unused]] void noteAlloc(void* p, size_t n) {
    if (!p || !g_on.load(std::memory_order_relaxed)) return;
    ++g_allocs;
    g_bytes += static_cast<long long>(n);
    g_live += static_cast<long long>(malloc_usable_size(p));
    if (g_live > g_peak) g_peak = g_live;
}
[[maybe_unused]] void noteFree(void* p) {
    if (!p || !g_on.load(std::memory_order_relaxed)) return;
    ++g_frees;
    g_live -= static_cast<long long>(malloc_usable_size(p));
}
}  // namespace

#ifndef HPPM_SANITIZED
extern "C" {
void* malloc(size_t n) {
    void* p = __libc_malloc(n);
    noteAlloc(p, n);
    return p;
}
void* calloc(size_t k, size_t n) {
    void* p = __libc_calloc(k, n);
    noteAlloc(p, k * n);
    return p;
}
void* realloc(void* q, size_t n) {
    noteFree(q);
    void* p = __libc_realloc(q, n);
    noteAlloc(p, n);
    return p;
}
void free(void* p) {
    noteFree(p);
    __libc_free(p);
}
}
#endif

namespace hppm::bench {

void allocStart() {
    g_on = false;
    g_allocs = g_frees = g_bytes = g_live = g_peak = 0;
    g_on = true;
}

bool allocHookActive() {
#ifdef HPPM_SANITIZED
    return false;
#else
    return true;
#endif
}

AllocCounters allocStop() {
    g_on = false;
    return {g_allocs, g_frees, g_bytes, g_live, g_peak};
}

}  // namespace hppm::bench
