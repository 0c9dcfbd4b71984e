#include "backends/embree/embree_bvh_builder.h"

#include <atomic>
#include <new>
#include <string>
#include <vector>

#include <embree3/rtcore.h>
#include <tbb/parallel_for.h>

#include "backends/embree/embree_api.h"

namespace sphereflake {
namespace {

// The callbacks of rtcBuildBVH, as Embree's bvh_builder tutorial writes them: nodes live in
// Embree's thread-local allocator, sized to their children.

void* create_node(RTCThreadLocalAllocator alloc, unsigned count, void*) {
    const std::size_t bytes =
        sizeof(BuildNode) + count * (sizeof(BuildNode*) + sizeof(BuildBox));
    void* memory = rtcThreadLocalAlloc(alloc, bytes, alignof(BuildNode*));
    return new (memory) BuildNode{count, 0};
}

void set_children(void* node, void** children, unsigned count, void*) {
    auto* out = reinterpret_cast<const BuildNode**>(static_cast<BuildNode*>(node) + 1);
    for (unsigned i = 0; i < count; ++i) out[i] = static_cast<const BuildNode*>(children[i]);
}

void set_bounds(void* node, const RTCBounds** bounds, unsigned count, void*) {
    auto* out = const_cast<BuildBox*>(static_cast<const BuildNode*>(node)->bounds().data());
    for (unsigned i = 0; i < count; ++i) {
        const RTCBounds& b = *bounds[i];
        out[i] = BuildBox{{b.lower_x, b.lower_y, b.lower_z}, {b.upper_x, b.upper_y, b.upper_z}};
    }
}

void* create_leaf(RTCThreadLocalAllocator alloc, const RTCBuildPrimitive* prims, size_t count,
                  void*) {
    const std::size_t bytes = sizeof(BuildNode) + count * sizeof(std::uint32_t);
    void* memory = rtcThreadLocalAlloc(alloc, bytes, alignof(BuildNode*));
    auto* leaf = new (memory) BuildNode{static_cast<std::uint32_t>(count), 1};
    auto* ids = reinterpret_cast<std::uint32_t*>(leaf + 1);
    for (std::size_t i = 0; i < count; ++i) ids[i] = prims[i].primID;
    return leaf;
}

}  // namespace

struct BuiltBvh::Impl {
    RTCDevice device = nullptr;
    RTCBVH bvh = nullptr;
    std::string error;
    std::atomic<std::int64_t> bytes{0};
};

BuiltBvh::BuiltBvh() : impl_(std::make_unique<Impl>()) {}

BuiltBvh::~BuiltBvh() {
    if (impl_->bvh) rtcReleaseBVH(impl_->bvh);
    if (impl_->device) rtcReleaseDevice(impl_->device);
}

std::uint64_t BuiltBvh::tree_bytes() const {
    return static_cast<std::uint64_t>(std::max<std::int64_t>(impl_->bytes, 0));
}

std::unique_ptr<BuiltBvh> build_bvh_with_embree(
    std::uint64_t count, const std::function<BuildBox(std::uint32_t)>& box_of,
    const BvhBuildSettings& settings) {
    std::unique_ptr<BuiltBvh> built(new BuiltBvh());
    BuiltBvh::Impl& m = *built->impl_;
    m.device = rtcNewDevice(nullptr);
    if (!m.device) throw EmbreeError("Embree: cannot create a device");
    rtcSetDeviceErrorFunction(
        m.device,
        [](void* user, RTCError, const char* message) {
            static_cast<BuiltBvh::Impl*>(user)->error = message ? message : "unknown error";
        },
        &m);
    rtcSetDeviceMemoryMonitorFunction(
        m.device,
        [](void* user, ssize_t bytes, bool) {
            static_cast<BuiltBvh::Impl*>(user)->bytes += bytes;
            return true;
        },
        &m);
    m.bvh = rtcNewBVH(m.device);

    // Build primitives (32 bytes each): freed as soon as the tree is built.
    std::vector<RTCBuildPrimitive> prims(count);
    tbb::parallel_for(std::uint64_t(0), count, [&](std::uint64_t i) {
        const BuildBox b = box_of(static_cast<std::uint32_t>(i));
        prims[i] = RTCBuildPrimitive{b.lower.x, b.lower.y, b.lower.z, 0,
                                     b.upper.x, b.upper.y, b.upper.z, static_cast<unsigned>(i)};
    });

    RTCBuildArguments args = rtcDefaultBuildArguments();
    args.buildQuality = RTC_BUILD_QUALITY_MEDIUM;  // binned SAH, no spatial splits
    args.maxBranchingFactor = settings.branching;
    args.maxDepth = settings.max_depth;
    args.maxLeafSize = settings.max_leaf_size;
    args.traversalCost = settings.traversal_cost;
    args.intersectionCost = settings.intersection_cost;
    args.bvh = m.bvh;
    args.primitives = prims.data();
    args.primitiveCount = prims.size();
    args.primitiveArrayCapacity = prims.size();
    args.createNode = create_node;
    args.setNodeChildren = set_children;
    args.setNodeBounds = set_bounds;
    args.createLeaf = create_leaf;
    args.userPtr = nullptr;
    built->root_ = static_cast<const BuildNode*>(rtcBuildBVH(&args));
    if (!m.error.empty()) throw EmbreeError("Embree builder: " + m.error);
    if (!built->root_) throw EmbreeError("Embree builder: no tree");
    return built;
}

}  // namespace sphereflake
