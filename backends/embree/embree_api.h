#pragma once
// The one place that calls Embree. An Embree 4 port changes this file and embree_api.cpp
// only: v4 drops the intersect context argument of rtcIntersect1/rtcOccluded1 (it moves
// into RTCIntersectArguments) and wants valid[i] honoured in user callbacks.

#include <cstdint>
#include <span>
#include <stdexcept>

#include <glm/vec3.hpp>
#include <glm/vec4.hpp>

#include "backends/embree/embree_backend.h"
#include "core/float_ray.h"

namespace sphereflake {

/// An Embree error, turned into a message by the device's error callback.
struct EmbreeError : std::runtime_error {
    using std::runtime_error::runtime_error;
};

/// One float ray's answer from Embree: sphere id (kNoStoredSphere for a miss) and float t.
struct EmbreeAnswer {
    std::uint32_t sphere;
    float t;
};

/// Device plus committed scene holding the spheres as one geometry.
class EmbreeScene {
  public:
    /// `spheres` must outlive the scene (user callbacks and Embree's buffer read it).
    EmbreeScene(EmbreeGeometry geometry, const EmbreeOptions& options,
                std::span<const glm::vec4> spheres);
    ~EmbreeScene();
    EmbreeScene(const EmbreeScene&) = delete;
    EmbreeScene& operator=(const EmbreeScene&) = delete;

    /// Closest hits of traceable float rays, by the query path the options chose. With
    /// `sphere_tests`, user geometry's callbacks add their sphere tests to it (built-in
    /// spheres count nothing).
    void intersect(std::span<const FloatRay> rays, std::span<EmbreeAnswer> out,
                   std::uint64_t* sphere_tests = nullptr) const;
    /// Any-hit answers (1 = occluded) of traceable float rays; `sphere_tests` as above.
    void occluded(std::span<const FloatRay> rays, std::span<std::uint8_t> out,
                  std::uint64_t* sphere_tests = nullptr) const;

    /// Bytes Embree reports for its BVH and buffers (device memory monitor).
    std::uint64_t memory_bytes() const;

  private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

}  // namespace sphereflake
