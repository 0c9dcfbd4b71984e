#pragma once
// bvh specs that force each ISA this machine runs, so the exactness tests cover every walk
// built into the binary, not only the one dispatch picks.

#include <string>
#include <vector>

#include "backends/common/isa.h"

namespace sphereflake::test {

/// "bvh2:isa=sse2", ... for every layout in `keys` and every ISA the CPU runs.
inline std::vector<std::string> bvh_isa_specs(const std::vector<std::string>& keys = {
                                                  "bvh2", "bvh4", "bvh8"}) {
    std::vector<std::string> specs;
    for (Isa isa : {Isa::kSse2, Isa::kAvx2, Isa::kAvx512}) {
        if (!cpu_supports(isa)) continue;
        for (const std::string& key : keys)
            specs.push_back(key + ":isa=" + std::string(isa_name(isa)));
    }
    return specs;
}

}  // namespace sphereflake::test
