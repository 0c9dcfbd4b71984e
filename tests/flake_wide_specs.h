#pragma once
// flake-wide, flake-procedural and skiparray specs that force each ISA this machine runs (and
// each walk), so the exactness tests cover every variant built into the binary, not only the
// one dispatch picks.

#include <string>
#include <vector>

#include "backends/common/isa.h"

namespace sphereflake::test {

inline std::vector<std::string> flake_wide_specs() {
    std::vector<std::string> specs;
    for (Isa isa : {Isa::kSse2, Isa::kAvx2, Isa::kAvx512}) {
        if (!cpu_supports(isa)) continue;
        for (const char* walk : {"single", "packet"})
            specs.push_back("flake-wide:isa=" + std::string(isa_name(isa)) + ",walk=" + walk);
    }
    return specs;
}

/// flake-procedural specs forcing each ISA this machine runs, with each walk.
inline std::vector<std::string> flake_procedural_specs() {
    std::vector<std::string> specs;
    for (Isa isa : {Isa::kSse2, Isa::kAvx2, Isa::kAvx512}) {
        if (!cpu_supports(isa)) continue;
        for (const char* walk : {"single", "packet"})
            specs.push_back("flake-procedural:isa=" + std::string(isa_name(isa)) +
                            ",walk=" + walk);
    }
    return specs;
}

/// skiparray specs forcing each ISA this machine runs.
inline std::vector<std::string> skiparray_specs() {
    std::vector<std::string> specs;
    for (Isa isa : {Isa::kSse2, Isa::kAvx2, Isa::kAvx512})
        if (cpu_supports(isa)) specs.push_back("skiparray:isa=" + std::string(isa_name(isa)));
    return specs;
}

}  // namespace sphereflake::test
