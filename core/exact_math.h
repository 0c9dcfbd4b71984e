#pragma once
// Vector arithmetic in the exact order of the 2005 program, so that a double computed here
// is bit-for-bit the double it computed. Written out rather than left to GLM so that the
// evaluation order is a visible contract, not an implementation detail of a library.

#include <cmath>

#include <glm/vec3.hpp>

namespace sphereflake {

// Always inlined: the walks compiled once per ISA (backends/common/isa_variants.cmake) call
// these too, and an out-of-line copy built for AVX-512 must never stand in for the others'
// at link time (the same reason as core/float_ray.h's).

/// (x*x' + y*y') + z*z', left to right.
[[gnu::always_inline]] inline double dot(const glm::dvec3& a, const glm::dvec3& b) {
    return a.x * b.x + a.y * b.y + a.z * b.z;
}

[[gnu::always_inline]] inline glm::dvec3 cross(const glm::dvec3& a, const glm::dvec3& b) {
    return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}

/// v * (1 / sqrt(v.v)): a reciprocal, then three products (not three divisions).
[[gnu::always_inline]] inline glm::dvec3 normalize(const glm::dvec3& v) {
    return v * (1.0 / std::sqrt(dot(v, v)));
}

}  // namespace sphereflake
