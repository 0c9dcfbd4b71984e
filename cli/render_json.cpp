#include "cli/render_json.h"

namespace sphereflake::cli {
namespace {

nlohmann::ordered_json rays_json(const RayCounts& c) {
    nlohmann::ordered_json depths = nlohmann::ordered_json::array();
    for (std::size_t d = 1; d < c.traced.size() && c.traced[d] > 0; ++d)
        depths.push_back({{"depth", d},
                          {"rays", c.traced[d]},
                          {"hits", c.hits[d]},
                          {"shadow", c.shadow[d]}});
    return {{"eye", c.eye()},
            {"eye_hits", c.eye_hits()},
            {"reflected", c.reflected()},
            {"shadow", c.shadow_total()},
            {"by_depth", depths}};
}

nlohmann::ordered_json phases_json(const PhaseSeconds& p) {
    return {{"eye", p.eye},
            {"reflected", p.reflected},
            {"shadow_from_spheres", p.shadow_from_spheres},
            {"shadow_from_floor", p.shadow_from_floor},
            {"renderer", p.renderer}};
}

}  // namespace

void add_rays_and_phases(nlohmann::ordered_json& out, const RenderStats& render,
                         bool corner_rays) {
    out["rays_by_kind"] = rays_json(render.counts);
    if (corner_rays) out["phase_thread_seconds"] = phases_json(render.phases);
}

}  // namespace sphereflake::cli
