#include "backends/common/walk_options.h"

#include <stdexcept>
#include <string_view>

#include "core/backend_options.h"

namespace sphereflake {

WalkOptions parse_walk_options(const std::string& backend, const std::string& options) {
    constexpr const char* kAllowed =
        "allowed: isa=sse2|avx2|avx512, walk=auto|single|packet, flight=1|2|4|8";
    WalkOptions parsed;
    for (const BackendOption& option : split_backend_options(backend, options, kAllowed)) {
        const std::string& word = option.word;
        if (option.name == "isa" && option.has_value) {
            parsed.isa = parse_isa(option.value);
        } else if (word == "walk=auto") {
            parsed.rule = WalkRule::kAuto;
        } else if (word == "walk=single") {
            parsed.rule = WalkRule::kSingle;
        } else if (word == "walk=packet") {
            parsed.rule = WalkRule::kPacket;
        } else if (word == "flight=1" || word == "flight=2" || word == "flight=4" ||
                   word == "flight=8") {
            parsed.in_flight = word.back() - '0';
        } else {
            throw std::invalid_argument(backend + ": unknown option '" + word + "'; " +
                                        kAllowed);
        }
    }
    return parsed;
}

}  // namespace sphereflake
