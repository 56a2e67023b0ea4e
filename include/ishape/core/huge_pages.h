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

}  // namespace ishape
