#pragma once
// A scene as NFF, the format SPD's programs write (SPD-BALLS.md, "NFF, as balls writes
// it"): the same line kinds in the same order as SPD's balls, every number with C's %g.

#include <cstdint>
#include <cstdio>

#include "core/scene.h"

namespace sphereflake {

/// An upper bound of the bytes write_nff() writes for `level`: the fixed lines plus the
/// longest a sphere line can be (4 numbers of %g, at most 13 characters each).
std::uint64_t nff_size_bound(int level);

/// Writes `scene` with a `level` flake to `out`: background, view, lights, floor material
/// and polygon, sphere material, spheres in pre-order. The 2005 scene's directional light,
/// which NFF cannot say, is written as a far positional one with a comment line saying
/// so. Returns false as soon as a write fails (errno says why).
bool write_nff(std::FILE* out, const Scene& scene, int level);

}  // namespace sphereflake
