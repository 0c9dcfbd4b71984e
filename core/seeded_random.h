#pragma once
// Seeded random numbers that are the same on every machine: mt19937_64 with doubles made
// from its bits, not from a library distribution (whose algorithms differ between
// standard libraries). For test and benchmark ray sets.

#include <cmath>
#include <cstdint>
#include <random>

#include <glm/vec3.hpp>

#include "core/exact_math.h"

namespace sphereflake {

class SeededRandom {
  public:
    explicit SeededRandom(std::uint64_t seed) : engine_(seed) {}

    /// Uniform in [0, 1) from the top 53 bits.
    double uniform() { return static_cast<double>(engine_() >> 11) * 0x1p-53; }
    double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
    /// A direction, uniform on the unit sphere (rejection from the cube).
    glm::dvec3 unit_vector() {
        for (;;) {
            const glm::dvec3 v(uniform(-1, 1), uniform(-1, 1), uniform(-1, 1));
            const double len_sq = dot(v, v);
            if (len_sq > 1e-6 && len_sq <= 1) return v / std::sqrt(len_sq);
        }
    }
    /// A point, uniform in the ball of `radius` about the origin.
    glm::dvec3 in_ball(double radius) {
        return unit_vector() * (radius * std::cbrt(uniform()));
    }
    std::uint64_t below(std::uint64_t n) { return engine_() % n; }

  private:
    std::mt19937_64 engine_;
};

}  // namespace sphereflake
