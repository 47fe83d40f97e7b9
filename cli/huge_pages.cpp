// The keybake executable's operator new: large blocks (a pose's positions, a face list, a
// morph target being written) start on a 2 MiB boundary and are marked for transparent huge
// pages, so that first touching them costs one page fault per 2 MiB instead of one per
// 4 KiB. A bake touches tens of megabytes of fresh memory, and on a virtual machine each
// fault is dear: on the development VM (THP "madvise") this took a 5 x 232k-vertex .glb bake
// from 0.32-0.35 s to 0.21-0.23 s (docs/performance.md). Memory comes from malloc and goes back
// with free, as the library's own operator new and delete do; only the alignment and the
// advice differ. Blocks under 512 KiB are plain malloc.
//
// Linked into the keybake executable (and keybake_tests, which check it): never into the
// Python module (it would replace operator new for the whole Python process), and left out
// under AddressSanitizer, whose own operator new checks every allocation.
#include <malloc.h>
#include <sys/mman.h>

#include <cstdlib>
#include <new>

#if defined(__has_feature)
#if __has_feature(address_sanitizer)
#define KB_NO_HUGE_PAGES 1
#endif
#endif
#if defined(__SANITIZE_ADDRESS__)
#define KB_NO_HUGE_PAGES 1
#endif

#if defined(MADV_HUGEPAGE) && !defined(KB_NO_HUGE_PAGES)

namespace {

constexpr size_t kHugePage = size_t(2) << 20;
// Blocks from this size up go on huge pages, rounded up to whole ones. A 127k-vertex
// Blender character's positions (1.5 MB), texture coordinates (1.0 MB) and face indices
// (2.0 MB, just under 2 MiB) took 4 KiB faults at ~9 us each here: a 5-pose .glb bake
// 67-73 -> 49-55 ms with them on huge pages, for 5 MB more at the peak (36.4 -> 41.3 MB);
// from 256 KiB up, no faster and 3 MB more (docs/performance.md).
constexpr size_t kHugeFrom = size_t(512) << 10;
// Fixing the mmap threshold also fixes glibc's trim threshold at its 128 KiB default: a
// freed block at the top of the heap (a 192 KiB staging buffer, a file's write buffer)
// was given back and faulted in again by the next. Freed heap up to this much is kept.
constexpr size_t kTrimAt = size_t(64) << 20;

// Blocks of a huge page or more always get their own mapping, given back when freed: glibc
// otherwise raises that threshold as large blocks are freed and serves the next ones from
// its heap, whose advised ranges small blocks then share (a whole huge page resident for a
// few of them). Measured on the 5 x 232k .glb bake: 0.22-0.24 s -> 0.15-0.20 s, and 1 to 3
// MB less at the peak (docs/performance.md). The renderer sets its own (render/
// plugin_loader.cpp: llvmpipe's buffers stay in the heap). So every block from kHugeFrom up
// (rounded up to whole huge pages) is mapped when allocated and unmapped when freed: code
// that allocates one per frame keeps it instead (io/mesh_writers.cpp's encoder buffer).
[[gnu::constructor]] void fixed_mmap_threshold() {
    mallopt(M_MMAP_THRESHOLD, int(kHugePage));
    mallopt(M_TRIM_THRESHOLD, int(kTrimAt));
}

void* allocate(size_t size) {
    for (;;) {
        void* p = nullptr;
        if (size >= kHugeFrom) {
            // Whole huge pages, the tail too: in small pages the tail of a 2.8 MB array
            // alone costs ~200 faults at ~16 us each here (5 x 232k bake: 5 300 faults ->
            // 1 360, 0.16-0.19 s -> 0.13-0.14 s), for up to 2 MiB more resident per block
            // (1.5 MiB for one of 512 KiB).
            // Advice, never an error when the kernel declines it.
            const size_t whole = (size + kHugePage - 1) & ~(kHugePage - 1);
            if (whole >= size && posix_memalign(&p, kHugePage, whole) != 0) p = nullptr;
            if (p) madvise(p, whole, MADV_HUGEPAGE);
        } else {
            p = std::malloc(size ? size : 1);
        }
        if (p) return p;
        std::new_handler handler = std::get_new_handler();
        if (!handler) throw std::bad_alloc();
        handler();
    }
}

}  // namespace

void* operator new(size_t size) {
    return allocate(size);
}
void* operator new[](size_t size) {
    return allocate(size);
}
void operator delete(void* p) noexcept {
    std::free(p);
}
void operator delete[](void* p) noexcept {
    std::free(p);
}
void operator delete(void* p, size_t) noexcept {
    std::free(p);
}
void operator delete[](void* p, size_t) noexcept {
    std::free(p);
}

#endif
