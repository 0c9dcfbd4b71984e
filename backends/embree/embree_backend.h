#pragma once
// embree-user and embree-spheres: the flake traced by Embree. Only this folder includes
// Embree headers; embree_api.cpp holds every call that differs between Embree 3 and 4.

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include <glm/vec4.hpp>

#include "core/backend.h"

namespace sphereflake {

/// Embree's build settings, from the options after the key ("quality=high,compact").
struct EmbreeOptions {
    enum class Quality { kLow, kMedium, kHigh } quality = Quality::kMedium;
    /// How batches reach Embree: a loop of rtcIntersect1, packets of 4/8/16, or one stream.
    /// Packets of 8 measured fastest here (docs/comparing.md), so they are the default.
    enum class Path { kSingle, kPacket4, kPacket8, kPacket16, kStream } path = Path::kPacket8;
    bool compact = false;
    bool robust = false;
};

/// Parses "quality=low|medium|high", "path=1|4|8|16|stream", "compact", "robust",
/// comma-separated; throws
/// std::invalid_argument naming the bad part and what is allowed.
EmbreeOptions parse_embree_options(const std::string& text);

/// The Embree version this program was built against ("3.13.5"), for benchmark contexts.
std::string embree_version();

/// How the spheres reach Embree.
enum class EmbreeGeometry {
    kUser,     ///< user geometry: our bounds, intersect and occluded callbacks
    kSpheres,  ///< Embree's built-in RTC_GEOMETRY_TYPE_SPHERE_POINT and its intersector
};

class EmbreeScene;  // the Embree device and scene (embree_api.h)

template <EmbreeGeometry G>
class EmbreeBackend final : public Backend {
  public:
    explicit EmbreeBackend(EmbreeOptions options);
    ~EmbreeBackend() override;

    static std::uint64_t estimate_bytes(int level);

    void intersect(std::span<const Ray> rays, std::span<Hit> hits) const override;
    void occluded(std::span<const Ray> rays, std::span<std::uint8_t> blocked) const override;
    /// embree-user: the sphere tests its callbacks make (Embree's walk is not counted, so
    /// walk_counted is false); embree-spheres: nullopt.
    std::optional<TraversalCounts> count_traversal(std::span<const Ray> rays,
                                                   bool any_hit) const override;

  private:
    BuildStats build_structure(const FlakeLayout& layout) override;

    EmbreeOptions options_;
    std::vector<glm::vec4> spheres_;  ///< centre and radius, the floats skiparray stores
    std::unique_ptr<EmbreeScene> scene_;
};

extern template class EmbreeBackend<EmbreeGeometry::kUser>;
extern template class EmbreeBackend<EmbreeGeometry::kSpheres>;
using EmbreeUser = EmbreeBackend<EmbreeGeometry::kUser>;
using EmbreeSpheres = EmbreeBackend<EmbreeGeometry::kSpheres>;

}  // namespace sphereflake
