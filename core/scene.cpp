#include "core/scene.h"

#include <array>
#include <cmath>

namespace sphereflake {
namespace {

// SPD-BALLS.md, "View, lights, surfaces": what SPD's NFF file states.
constexpr std::array<glm::dvec3, 3> kBallsLights = {glm::dvec3(4, 3, 2), glm::dvec3(1, -4, 4),
                                                    glm::dvec3(-3, 1, 5)};
// SPD's suggestion for each light and the ambient term: sqrt(lights) / (2 lights).
const double kBallsIntensity = std::sqrt(3.0) / 6.0;
const Floor kBallsFloor{-0.5, 12.0, Surface{{1.0, 0.75, 0.33}, 0.8, 0.0, 100000, 0, 1}};
// The Phong exponent SPD writes for a 37-degree highlight: ln(0.5) / ln(cos 37 deg).
const double kBallsShine = std::log(0.5) / std::log(std::cos(37.0 * M_PI / 180.0));

}  // namespace

const Scene& scene_2005() {
    static const Scene scene{
        .name = "2005",
        .placement = Placement::k2005,
        .default_level = 6,
        .default_size = 1024,
        .default_spp = 4,
        .corner_rays = false,
        .max_depth = 1,
        .background = glm::dvec3(0.0),
        // The 2005 camera as an NFF view would say it (export only; core/camera.h traces
        // it): eye (0, 0, -4.5) looking down +z with +y up, rows max(W, H) apart over H - 1.
        .view = {{0, 0, -4.5},
                 {0, 0, 0},
                 {0, 1, 0},
                 2 * std::atan(0.5 * 1023 / 1024) * 180 / M_PI,
                 0,
                 1024,
                 1024},
        .lights = {},
        .light_intensity = 1.0,
        .floor = nullptr,
        .sphere_surface = Surface{{1, 1, 1}, 1, 0, 0, 0, 1},
    };
    return scene;
}

const Scene& scene_balls() {
    static const Scene scene{
        .name = "balls",
        .placement = Placement::kSpd,
        .default_level = 5,
        .default_size = 512,
        .default_spp = 1,
        .corner_rays = true,
        .max_depth = 5,
        .background = glm::dvec3(0.078, 0.361, 0.753),
        .view = {{2.1, 1.3, 1.7}, {0, 0, 0}, {0, 0, 1}, 45.0, 0.01, 512, 512},
        .lights = kBallsLights,
        .light_intensity = kBallsIntensity,
        .floor = &kBallsFloor,
        .sphere_surface = Surface{{1.0, 0.9, 0.7}, 0.5, 0.5, kBallsShine, 0, 1},
    };
    return scene;
}

const Scene* find_scene(std::string_view name) {
    if (name == "2005") return &scene_2005();
    if (name == "balls") return &scene_balls();
    return nullptr;
}

std::string_view scene_names() {
    return "2005, balls";
}

}  // namespace sphereflake
