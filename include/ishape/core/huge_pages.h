// include/ishape/core/huge_pages.h
#pragma once

namespace ishape {

// Restarts the program once with glibc's malloc tunable `glibc.malloc.hugetlb=1`, so large
// allocations (the flat triangulation arrays, CGAL's cell blocks) are backed by transparent huge
// pages where the system allows them on request (THP "madvise" mode, Debian's default). Page
// faults on first touch were a sixth of the 3D run time on 4 KiB pages; on 2 MiB pages the 3D
// stages ran 25-50% faster (docs/performance-3d.md). Does nothing when the tunable is already
// set, when ISHAPE_NO_HUGE_PAGES is set, or when the restart fails (the program just goes on).
// Call first thing in main.
void restart_with_huge_pages(char** argv);

// Keeps freed memory in the process for reuse instead of returning it to the system (glibc's
// M_MMAP_MAX 0, M_TRIM_THRESHOLD at its largest). The in-memory 3D stages allocate and free
// per-cell and per-triangle arrays many times; each large block came fresh from the system and
// its huge pages were zeroed by the kernel again: on 10^6 points 26 800 page faults, 15% of the
// samples in the kernel's page zeroing (now 3 400). Costs about 5% more peak memory there
// (docs/performance-3d.md). Also one malloc arena for every thread (M_ARENA_MAX 1): parallel
// CGAL's insertion frees its cells into a worker's arena, which the main thread's next arrays
// could not reuse (10^6 points on two threads: the Delaunay stage 8.6 -> 7.5 s). For one-tile
// runs; the tiled pipeline returns its heap on purpose (tiles/tiled_bc0.cpp).
void keep_freed_memory();

}  // namespace ishape
