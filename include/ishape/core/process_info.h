// include/ishape/core/process_info.h
#pragma once
#include <string>

namespace ishape {

// Peak resident memory of this process in bytes (VmHWM), 0 where /proc is not available.
long peak_rss_bytes();
// Resident memory now (VmRSS), 0 where /proc is not available.
long current_rss_bytes();

// Hands the heap memory malloc keeps for reuse back to the system (glibc's malloc_trim; nothing
// elsewhere): before a step allocates arrays of other sizes than the ones just freed.
void return_free_heap();

// Everything readable from a file descriptor until end of file (a child's pipe); closes it.
std::string read_until_closed(int fd);

}  // namespace ishape
