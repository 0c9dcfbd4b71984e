#pragma once
// Renders a scene (core/scene.h): the 2005 one by core/renderer.h's two-batch tracer, one
// with reflections generation by generation (docs/scene.md, "How a frame is traced").

#include <optional>
#include <vector>

#include "core/renderer.h"
#include "core/scene.h"

namespace sphereflake {

/// Renders `scene` at `view` (its size; spp only for the 2005 scene) with `backend`, which
/// must have been built with the scene's placement. Bit-identical whatever the thread
/// count. Runs on the calling thread's TBB arena.
RenderResult render_scene(const Backend& backend, const Scene& scene, const View& view,
                          const RenderProgress& progress = {});

/// The secondary rays of a balls-like render, as the backend was asked them: every
/// reflection ray (all depths) and every shadow ray toward the lights, in tile order (so the
/// same whatever the thread count). For the benchmark's ray sets.
struct SecondaryRays {
    std::vector<Ray> reflected, shadow;
};

/// The walk's work over every ray a render_scene() of `scene` traces (eye, shadow and
/// reflection rays, in the render's own batches), from the backend's counting walks in a
/// separate, untimed pass; nullopt where the backend does not count.
std::optional<TraversalCounts> count_scene(const Backend& backend, const Scene& scene,
                                           const View& view);

/// render_scene() of a scene with reflections, keeping its secondary rays.
SecondaryRays capture_secondary_rays(const Backend& backend, const Scene& scene,
                                     const View& view);

}  // namespace sphereflake
