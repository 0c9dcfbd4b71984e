#pragma once
// Several single-ray walks kept in flight and stepped in turn, a family each: one ray's walk
// is a single chain of dependent loads and tests, and the core overlaps several such chains
// (measured in docs/experiments.md: four in flight against one, random rays 1.3-1.6x). Shared
// by flake-wide's and flake-procedural's single-ray walks. Per-ISA code.

namespace sphereflake::SPHEREFLAKE_ISA_NS {

/// Walks rays 0 to n - 1 with kInFlight walkers. begin(walker, k) sets a walker on ray k
/// and returns true when the ray has families left to visit; when it returns false the ray
/// is finished, and begin has reported it. Each walker then gets step(walker) until
/// walker.done(), and finish(k, walker) is called.
template <int kInFlight, typename Walker, typename Begin, typename Step, typename Finish>
[[gnu::always_inline]] inline void walk_in_turn(Walker* walkers, int n, Begin&& begin,
                                                Step&& step, Finish&& finish) {
    int ray_of[kInFlight];
    int next = 0, running = 0;
    // Gives walker i the next ray with families left; rays without finish at once.
    const auto refill = [&](int i) {
        ray_of[i] = -1;
        for (; next < n; ++next) {
            if (!begin(walkers[i], next)) continue;
            ray_of[i] = next++;
            ++running;
            return;
        }
    };
    for (int i = 0; i < kInFlight; ++i) refill(i);
    while (running > 0) {
        for (int i = 0; i < kInFlight; ++i) {
            if (ray_of[i] < 0) continue;
            step(walkers[i]);
            if (!walkers[i].done()) continue;
            finish(ray_of[i], walkers[i]);
            --running;
            refill(i);
        }
    }
}

}  // namespace sphereflake::SPHEREFLAKE_ISA_NS
