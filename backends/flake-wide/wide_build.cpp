// The wide flake's build for one ISA: the generator's families placed in double lanes
// (backends/common/family_generator.h) and rounded into the breadth-first family array.

#include "backends/common/family_generator.h"
#include "backends/flake-wide/wide_scene.h"

namespace sphereflake::wide::SPHEREFLAKE_ISA_NS {

using namespace ::sphereflake::SPHEREFLAKE_ISA_NS;

/// Writes every family of a `layout` flake: the family of breadth-first node k is
/// families[k] (wide_scene.h), each lane its child's centre rounded to float.
void build_families(const FlakeLayout& layout, Family* families) {
    generate_families(layout, [&](const FamilyPlace& at, const PlacedFamily& placed) {
        Family& f = families[at.parent_breadth_index];
        for (int j = 0; j < 9; ++j) {
            f.x[j] = static_cast<float>(placed.cx[j]);
            f.y[j] = static_cast<float>(placed.cy[j]);
            f.z[j] = static_cast<float>(placed.cz[j]);
        }
    });
}

}  // namespace sphereflake::wide::SPHEREFLAKE_ISA_NS
