#include "backends/common/isa.h"

#include <stdexcept>

namespace sphereflake {

std::string_view isa_name(Isa isa) {
    switch (isa) {
        case Isa::kSse2:
            return "sse2";
        case Isa::kAvx2:
            return "avx2";
        case Isa::kAvx512:
            return "avx512";
    }
    return "?";
}

bool cpu_supports(Isa isa) {
    switch (isa) {
        case Isa::kSse2:
            return true;  // part of x86-64
        case Isa::kAvx2:
            return __builtin_cpu_supports("avx2");
        case Isa::kAvx512:
            return __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512bw") &&
                   __builtin_cpu_supports("avx512dq") && __builtin_cpu_supports("avx512vl");
    }
    return false;
}

Isa best_isa() {
    if (cpu_supports(Isa::kAvx512)) return Isa::kAvx512;
    if (cpu_supports(Isa::kAvx2)) return Isa::kAvx2;
    return Isa::kSse2;
}

std::string supported_isa_names() {
    std::string names;
    for (Isa isa : {Isa::kSse2, Isa::kAvx2, Isa::kAvx512}) {
        if (!cpu_supports(isa)) continue;
        if (!names.empty()) names += ", ";
        names += isa_name(isa);
    }
    return names;
}

Isa parse_isa(std::string_view name) {
    for (Isa isa : {Isa::kSse2, Isa::kAvx2, Isa::kAvx512}) {
        if (name != isa_name(isa)) continue;
        if (!cpu_supports(isa))
            throw std::invalid_argument("isa=" + std::string(name) +
                                        ": this CPU lacks it; it runs " +
                                        supported_isa_names());
        return isa;
    }
    throw std::invalid_argument("isa=" + std::string(name) +
                                ": unknown; allowed: sse2, avx2, avx512");
}

}  // namespace sphereflake
