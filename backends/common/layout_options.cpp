#include "backends/common/layout_options.h"

#include <stdexcept>

namespace sphereflake {

std::string allowed_layout_options(const LayoutOptionSet& set) {
    std::string allowed = "allowed: isa=sse2|avx2|avx512";
    if (set.walks) allowed += ", walk=auto|single|packet";
    if (!set.own.empty()) allowed += ", " + std::string(set.own);
    return allowed;
}

LayoutOptions parse_layout_options(std::string_view key, std::string_view options,
                                   const LayoutOptionSet& set) {
    const std::string allowed = allowed_layout_options(set);
    LayoutOptions parsed;
    for (const BackendOption& option : split_backend_options(key, options, allowed)) {
        const std::string& word = option.word;
        if (option.name == "isa" && option.has_value) {
            parsed.isa = parse_isa(option.value);
        } else if (set.walks && word == "walk=auto") {
            parsed.rule = WalkRule::kAuto;
        } else if (set.walks && word == "walk=single") {
            parsed.rule = WalkRule::kSingle;
        } else if (set.walks && word == "walk=packet") {
            parsed.rule = WalkRule::kPacket;
        } else if (!set.take_own || !set.take_own(option)) {
            throw std::invalid_argument(std::string(key) + ": unknown option or value '" +
                                        word + "'; " + allowed);
        }
    }
    return parsed;
}

std::string layout_options_summary(bool walks) {
    return "isa=" + std::string(isa_name(best_isa())) + " (this CPU: " + supported_isa_names() +
           ")" + (walks ? ", walk=auto|single|packet" : "");
}

std::vector<std::vector<std::string>> layout_variant_options(bool walks) {
    std::vector<std::vector<std::string>> axes(1);
    for (Isa isa : {Isa::kSse2, Isa::kAvx2, Isa::kAvx512})
        if (cpu_supports(isa)) axes[0].push_back("isa=" + std::string(isa_name(isa)));
    if (walks) axes.push_back({"walk=single", "walk=packet"});
    return axes;
}

}  // namespace sphereflake
