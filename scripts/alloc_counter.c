/* Counts a process's heap allocations, for scripts/benchmark_speed.py's re-allocation check.
 *
 *   cc -O2 -shared -fPIC -o alloc_counter.so scripts/alloc_counter.c
 *   HVR_ALLOC_COUNT_FILE=counts.json LD_PRELOAD=./alloc_counter.so hybrid-render ...
 *
 * Interposes malloc, calloc, realloc and the aligned allocators (C++'s operator new calls
 * malloc or aligned_alloc) and passes them on to glibc's own (__libc_*). At exit it writes one
 * JSON object to $HVR_ALLOC_COUNT_FILE: the number of calls and the bytes asked for, in all and
 * for requests of at least 64 KiB ("large": a frame's sample and partial buffers are; glibc
 * serves such requests with mmap at first, and mapped pages fault in anew each time).
 * Memory mapped by other means (mmap by Mesa, say) is not counted. The benchmark runs the same
 * scene with --frames 1 and --frames 2: the difference is what the second frame allocated.
 * glibc only (2.36 here): __libc_malloc and friends are its exported internals.
 */
#define _GNU_SOURCE
#include <errno.h>
#include <fcntl.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <unistd.h>

extern void* __libc_malloc(size_t n);
extern void* __libc_calloc(size_t count, size_t n);
extern void* __libc_realloc(void* p, size_t n);
extern void* __libc_memalign(size_t alignment, size_t n);

#define LARGE ((size_t)1 << 16)

static unsigned long long Calls, Bytes, LargeCalls, LargeBytes;

static void Count(size_t n)
{
  __atomic_fetch_add(&Calls, 1, __ATOMIC_RELAXED);
  __atomic_fetch_add(&Bytes, n, __ATOMIC_RELAXED);
  if (n >= LARGE)
  {
    __atomic_fetch_add(&LargeCalls, 1, __ATOMIC_RELAXED);
    __atomic_fetch_add(&LargeBytes, n, __ATOMIC_RELAXED);
  }
}

void* malloc(size_t n)
{
  Count(n);
  return __libc_malloc(n);
}

void* calloc(size_t count, size_t n)
{
  Count(count * n);
  return __libc_calloc(count, n);
}

void* realloc(void* p, size_t n)
{
  Count(n);
  return __libc_realloc(p, n);
}

void* memalign(size_t alignment, size_t n)
{
  Count(n);
  return __libc_memalign(alignment, n);
}

void* aligned_alloc(size_t alignment, size_t n)
{
  Count(n);
  return __libc_memalign(alignment, n);
}

int posix_memalign(void** out, size_t alignment, size_t n)
{
  if (alignment % sizeof(void*) != 0 || (alignment & (alignment - 1)) != 0)
  {
    return EINVAL;
  }
  Count(n);
  void* p = __libc_memalign(alignment, n);
  if (!p)
  {
    return ENOMEM;
  }
  *out = p;
  return 0;
}

__attribute__((destructor)) static void Report(void)
{
  const char* path = getenv("HVR_ALLOC_COUNT_FILE");
  if (!path || !*path)
  {
    return;
  }
  char text[256];
  const int len = snprintf(text,
    sizeof(text),
    "{\"allocations\": %llu, \"bytes\": %llu, \"large_allocations\": %llu, \"large_bytes\": %llu, "
    "\"large_threshold\": %zu}\n",
    __atomic_load_n(&Calls, __ATOMIC_RELAXED),
    __atomic_load_n(&Bytes, __ATOMIC_RELAXED),
    __atomic_load_n(&LargeCalls, __ATOMIC_RELAXED),
    __atomic_load_n(&LargeBytes, __ATOMIC_RELAXED),
    LARGE);
  const int fd = open(path, O_WRONLY | O_CREAT | O_TRUNC, 0644);
  if (fd >= 0 && len > 0)
  {
    ssize_t written = write(fd, text, (size_t)len);
    (void)written;
  }
  if (fd >= 0)
  {
    close(fd);
  }
}
