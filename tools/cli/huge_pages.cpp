// Transparent huge pages for the heap of the commands that move large arrays (build, sample, and
// batch, whose forked jobs inherit them).
// On the VMs we measure on, a page fault costs microseconds and a rig build touches every page of
// its buffers once: 25,800 faults on the 57-target ICT-like rig, a quarter of the CPU time. glibc
// (2.35+) madvises its heap for huge pages when the tunable glibc.malloc.hugetlb=1 is set, and
// tunables are read only at process start, so the CLI sets it and re-executes itself once.
// One malloc arena (glibc.malloc.arena_max=1) as well: each worker thread otherwise gets its own
// arena, whose memory is faulted in afresh (ICT-like 57-target rig: 5,900 minor faults and 0.12 s
// of system time with per-thread arenas, 2,400 and 0.04 s with one); the workers allocate a few
// times per target, so sharing the lock costs nothing measurable.
// Measured in docs/benchmarks.md; MORPHKIT_HUGE_PAGES=0 turns both off. The library never does this:
// an embedding program chooses its own allocator.
#include "cli.hpp"

#include <cstdlib>
#include <cstring>
#include <string>

#include <unistd.h>

namespace morphkit::cli {

void useHugePages(int argc, char** argv) {
    if (argc < 2 || (std::strcmp(argv[1], "build") != 0 && std::strcmp(argv[1], "sample") != 0 &&
                      std::strcmp(argv[1], "batch") != 0)) return;
    const char* off = std::getenv("MORPHKIT_HUGE_PAGES");
    if (off && std::strcmp(off, "0") == 0) return;
    const char* old = std::getenv("GLIBC_TUNABLES");
    const std::string before = old ? old : "";
    if (before.find("glibc.malloc.hugetlb") != std::string::npos) return;  // set by the user, or by us
    const std::string ours = "glibc.malloc.hugetlb=1:glibc.malloc.arena_max=1";
    const std::string tunables = before.empty() ? ours : before + ":" + ours;
    if (::setenv("GLIBC_TUNABLES", tunables.c_str(), 1) != 0) return;
    ::execv("/proc/self/exe", argv);
    // Not possible here (no /proc): run as we are, with the environment as it was.
    if (old) ::setenv("GLIBC_TUNABLES", old, 1);
    else ::unsetenv("GLIBC_TUNABLES");
}

}  // namespace morphkit::cli
