// How long this machine takes to hand a process N GiB of fresh anonymous memory, by the ways
// core/large_array.h could ask for it (docs/scale.md quotes its runs):
//
//   g++ -O2 -pthread -o /tmp/first_touch tools/first_touch.cpp
//   /tmp/first_touch MODE GIB      MODE: populate | touch | huge | huge-populate | populate-2
//
//   populate       mmap(MAP_POPULATE): the kernel faults every page in, one thread
//   touch          plain mmap, two threads write one byte per 4 KiB page
//   huge           madvise(MADV_HUGEPAGE), then two threads touch
//   huge-populate  madvise(MADV_HUGEPAGE), then MADV_POPULATE_WRITE from two threads
//   populate-2     MADV_POPULATE_WRITE from two threads, 4 KiB pages
//
// Prints the seconds to map, to touch afterwards, in total, and the huge pages obtained.
#include <sys/mman.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <thread>
#include <vector>

#ifndef MADV_POPULATE_WRITE
#define MADV_POPULATE_WRITE 23  // Linux 5.14; older headers lack the name
#endif

namespace {

double seconds_since(std::chrono::steady_clock::time_point start) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

template <typename Work>
void on_two_threads(char* p, std::size_t bytes, Work work) {
    std::vector<std::thread> threads;
    for (int t = 0; t < 2; ++t) threads.emplace_back(work, p + t * (bytes / 2), bytes / 2);
    for (auto& t : threads) t.join();
}

}  // namespace

int main(int argc, char** argv) {
    const std::string modes = "populate|touch|huge|huge-populate|populate-2";
    if (argc != 3 || modes.find(argv[1]) == std::string::npos || std::atof(argv[2]) <= 0) {
        std::fprintf(stderr, "usage: first_touch %s GIB (GIB > 0)\n", modes.c_str());
        return 2;
    }
    const std::string mode = argv[1];
    const auto bytes = static_cast<std::size_t>(std::atof(argv[2]) * (1ull << 30)) & ~4095ull;
    const auto start = std::chrono::steady_clock::now();
    int flags = MAP_PRIVATE | MAP_ANONYMOUS;
    if (mode == "populate") flags |= MAP_POPULATE;
    auto* p = static_cast<char*>(mmap(nullptr, bytes, PROT_READ | PROT_WRITE, flags, -1, 0));
    if (p == MAP_FAILED) {
        std::perror("mmap");
        return 1;
    }
    if (mode == "huge" || mode == "huge-populate") madvise(p, bytes, MADV_HUGEPAGE);
    if (mode == "huge-populate" || mode == "populate-2")
        on_two_threads(p, bytes,
                       [](char* q, std::size_t n) { madvise(q, n, MADV_POPULATE_WRITE); });
    const double mapped = seconds_since(start);
    const auto touch_start = std::chrono::steady_clock::now();
    on_two_threads(p, bytes, [](char* q, std::size_t n) {
        for (std::size_t i = 0; i < n; i += 4096) q[i] = 1;
    });
    const double touched = seconds_since(touch_start);
    std::printf("%s %.1f GiB: map %.2f s, touch %.2f s, total %.2f s", mode.c_str(),
                bytes / double(1ull << 30), mapped, touched, mapped + touched);
    if (FILE* f = std::fopen("/proc/self/smaps_rollup", "r")) {
        char line[256];
        while (std::fgets(line, sizeof line, f))
            if (std::strstr(line, "AnonHugePages")) std::printf(", %s", line + 14);
        std::fclose(f);
    }
    std::printf("\n");
    return 0;
}
