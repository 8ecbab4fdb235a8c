#pragma once
// What a test can learn about its own process's memory: the bytes resident now, with
// allocations of more than 128 KiB kept in mappings of their own, so that freeing one
// gives its pages back and a later one of that size starts untouched (glibc otherwise
// raises its mmap threshold after such a free and serves the next from reused heap).

#include <malloc.h>
#include <unistd.h>

#include <fstream>

namespace fovea::testing {

// This process's resident memory in bytes (/proc/self/statm: size and resident pages).
inline long long resident_bytes() {
    ::mallopt(M_MMAP_THRESHOLD, 128 * 1024);
    std::ifstream in("/proc/self/statm");
    long long size = 0, resident = 0;
    in >> size >> resident;
    return resident * ::sysconf(_SC_PAGESIZE);
}

}  // namespace fovea::testing
