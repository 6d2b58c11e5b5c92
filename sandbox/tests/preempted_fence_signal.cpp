// Test-only LD_PRELOAD library: what a loaded machine does to Mesa's
// llvmpipe, on purpose, and a check for the use after free that follows.
//
// Mesa 22.3's llvmpipe (Debian bookworm's libgl1-mesa-dri 22.3.6) signals a
// scene's fence from each rasterizer thread as
//   mtx_lock(&fence->mutex); fence->count++; cnd_broadcast(...); mtx_unlock(...)
// while the main thread reads `count == rank` without that mutex
// (lp_fence_signalled) and, once it holds, may drop the last reference,
// which frees the fence. A rasterizer thread preempted after its count++
// then broadcasts and unlocks in freed memory: the unlock writes a 4-byte 0
// at fence + 8, the low half of the freed chunk's bk pointer, and glibc's
// malloc later follows that pointer: SIGSEGV in _int_malloc (dmesg of the
// failing run: "segfault at 7fab00000010 ... in libc.so.6[96eaf...]",
// _int_malloc+1071) or "corrupted double-linked list". That was the
// intermittent crash of the sandbox's window tests under a loaded ctest -j2.
//
// Two parts:
//  - The preemption, made likely: a thread named llvmpipe-N sleeps 0-8 ms on
//    entering pthread_cond_broadcast (in lp_fence_signal: count already
//    incremented, the mutex held), as a scheduler's time slice would.
//  - The use after free, caught when it happens rather than when malloc
//    trips over it: every freed block of an lp_fence's size (112 bytes,
//    120 usable) is filled with a pattern and held back (the last 512), not
//    reused; a delayed broadcast whose condition variable lies in a held
//    block aborts, naming it; and a held block leaving that quarantine, and
//    each one at exit, must still hold the pattern (a late unlock's 0), else
//    the process prints where it changed and aborts.
// At exit the sandbox prints how many rasterizer-thread broadcasts it
// delayed. The sandbox's tests run llvmpipe without rasterizer threads
// (LP_NUM_THREADS=0, run_sandbox.sh): under this library they must run
// clean and delay none; with rasterizer threads they often abort, and delay
// some (sandbox/tests/CMakeLists.txt).
#include <dlfcn.h>
#include <malloc.h>
#include <pthread.h>
#include <time.h>

#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>

extern "C" void __libc_free(void* p);  // glibc's own free, under this one

namespace {

constexpr size_t held_size = 120;  // malloc_usable_size(calloc(1, sizeof(struct lp_fence) = 112))
constexpr int held_count = 512;
constexpr unsigned char pattern = 0xa5;
unsigned char* held[held_count];
int next_held = 0;
std::atomic_flag held_lock = ATOMIC_FLAG_INIT;
long delayed = 0;  // rasterizer-thread broadcasts delayed (a count to print, not synchronised)

bool in_sandbox() { return std::strcmp(program_invocation_short_name, "pdtrack-sandbox") == 0; }

void check(const unsigned char* block) {
  for (size_t i = 0; i < held_size; ++i)
    if (block[i] != pattern) {
      std::fprintf(stderr,
                   "preempted-fence: use after free: a freed %zu-byte block at %p was written at offset %zu "
                   "(byte 0x%02x, pattern 0x%02x)\n",
                   held_size, static_cast<const void*>(block), i, block[i], pattern);
      std::abort();
    }
}

__attribute__((constructor)) void loaded() {
  // On stdout, which the test's log keeps: proof that the library was in the process.
  if (in_sandbox()) std::printf("preempted-fence: loaded\n");
}

__attribute__((destructor)) void unloaded() {
  if (!in_sandbox()) return;
  while (held_lock.test_and_set(std::memory_order_acquire)) {
  }
  for (const unsigned char* block : held)
    if (block) check(block);
  held_lock.clear(std::memory_order_release);
  std::printf("preempted-fence: %ld rasterizer-thread broadcasts delayed, no freed block written\n", delayed);
}

}  // namespace

extern "C" int pthread_cond_broadcast(pthread_cond_t* cond) {
  using broadcast_fn = int (*)(pthread_cond_t*);
  static broadcast_fn real = nullptr;
  if (!real) real = reinterpret_cast<broadcast_fn>(dlvsym(RTLD_NEXT, "pthread_cond_broadcast", "GLIBC_2.3.2"));
  char name[16] = "";
  pthread_getname_np(pthread_self(), name, sizeof name);
  if (std::strncmp(name, "llvmpipe-", 9) == 0) {
    ++delayed;
    timespec pause{0, long(std::rand() % 8000) * 1000L};  // 0-8 ms
    nanosleep(&pause, nullptr);
    // Freed meanwhile (the main thread saw count == rank and let the
    // fence go)? Then this broadcast, and the unlock after it, would run in
    // freed memory (here: the pattern, on which glibc's condvar lock spins).
    const auto* c = reinterpret_cast<const unsigned char*>(cond);
    while (held_lock.test_and_set(std::memory_order_acquire)) {
    }
    for (const unsigned char* block : held)
      if (block && c >= block && c < block + held_size) {
        std::fprintf(stderr,
                     "preempted-fence: use after free: a rasterizer thread broadcasts the condition variable at "
                     "%p inside a block freed at %p (%zu bytes) while it waited, and would then unlock its mutex\n",
                     static_cast<const void*>(c), static_cast<const void*>(block), held_size);
        std::abort();
      }
    held_lock.clear(std::memory_order_release);
  }
  return real(cond);
}

extern "C" void free(void* p) {
  if (!p || malloc_usable_size(p) != held_size) {
    __libc_free(p);
    return;
  }
  auto* block = static_cast<unsigned char*>(p);
  std::memset(block, pattern, held_size);
  while (held_lock.test_and_set(std::memory_order_acquire)) {
  }
  unsigned char* oldest = held[next_held];
  held[next_held] = block;
  next_held = (next_held + 1) % held_count;
  held_lock.clear(std::memory_order_release);
  if (oldest) {
    check(oldest);
    __libc_free(oldest);
  }
}
