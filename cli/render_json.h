#pragma once
// What `render --stats` and `compare --json` both say of a render: its rays by kind and, for a
// corner-ray scene, where its time went (docs/json.md).

#include <nlohmann/json.hpp>

#include "core/renderer.h"

namespace sphereflake::cli {

/// Adds `rays_by_kind` (the rays as SPD's table counts them: `eye`, `eye_hits`, `reflected`,
/// `shadow`, and `by_depth`, the eye ray being depth 1) and, where `corner_rays`,
/// `phase_thread_seconds` (PhaseSeconds: the 2005 tracer has no phases) to `out`.
void add_rays_and_phases(nlohmann::ordered_json& out, const RenderStats& render,
                         bool corner_rays);

}  // namespace sphereflake::cli
