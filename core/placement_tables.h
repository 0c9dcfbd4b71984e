#pragma once
// What a placement rule needs at every node, computed once and aligned for the lane loads
// of the code that places a family at a time (backends/common/family_lanes.h).

#include "core/flake_ring.h"
#include "core/flake_spd.h"
#include "core/placement.h"

namespace sphereflake::detail {

struct PlacementTables {
    Placement rule = Placement::k2005;
    RingTables ring;    ///< the 2005 rule's sines, cosines and lifts
    SpdDirections spd;  ///< SPD's directions
};

PlacementTables placement_tables(Placement rule);

}  // namespace sphereflake::detail
