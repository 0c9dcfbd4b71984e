#pragma once
// A scene as data: which flake (its placement rule), how it is viewed, lit, shaded and
// sampled, and how deep rays are traced (docs/scene.md). Two scenes: "2005", the 2005
// program's picture (the default), and "balls", SPD's sphereflake.

#include <span>
#include <string_view>

#include <glm/vec3.hpp>

#include "core/placement.h"

namespace sphereflake {

/// An NFF surface (`f` line): colour, diffuse kd, specular ks (reflection and highlight),
/// Phong exponent, transmission, index of refraction.
struct Surface {
    glm::dvec3 colour;
    double kd, ks, shine, transmission, ior;
};

/// An NFF view block: eye, target, up, the full angle between the top and bottom rows of
/// the image in degrees, hither, resolution.
struct SceneView {
    glm::dvec3 from, at, up;
    double angle_degrees;
    double hither;
    int width, height;
};

/// The floor: the square z = height with corners (+-half, +-half), normal +Z.
struct Floor {
    double height;
    double half;
    Surface surface;
};

struct Scene {
    std::string_view name;  ///< "2005" or "balls"
    Placement placement;
    int default_level;
    int default_size;  ///< the square image's side
    int default_spp;   ///< 2005: 4 rotated-grid samples; balls: 1 (the pixel's corners)
    /// Rays through the pixel corners, (W+1) x (H+1) of them, each pixel the mean of its
    /// four corners (SPD's rule); otherwise samples inside each pixel (the 2005 rule).
    bool corner_rays;
    int max_depth;  ///< rays in a path, the eye ray being depth 1 (1: no reflection)
    glm::dvec3 background;
    SceneView view;                      ///< balls; the 2005 camera is core/camera.h's
    std::span<const glm::dvec3> lights;  ///< positional lights (balls)
    double light_intensity;              ///< each light's, and the ambient term's
    const Floor* floor;                  ///< nullptr: no floor
    Surface sphere_surface;
};

/// The 2005 scene (SCENE.md).
const Scene& scene_2005();
/// SPD's balls scene (SPD-BALLS.md).
const Scene& scene_balls();
/// The scene named `name`, or nullptr.
const Scene* find_scene(std::string_view name);
/// "2005, balls".
std::string_view scene_names();

}  // namespace sphereflake
