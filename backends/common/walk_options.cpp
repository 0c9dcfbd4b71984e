#include "backends/common/walk_options.h"

#include <stdexcept>
#include <string_view>

namespace sphereflake {

WalkOptions parse_walk_options(const std::string& backend, const std::string& options) {
    WalkOptions parsed;
    std::string_view rest = options;
    while (!rest.empty()) {
        const auto comma = rest.find(',');
        const std::string_view word = rest.substr(0, comma);
        rest = comma == std::string_view::npos ? "" : rest.substr(comma + 1);
        if (word.rfind("isa=", 0) == 0) {
            parsed.isa = parse_isa(word.substr(4));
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
            throw std::invalid_argument(backend + ": unknown option '" + std::string(word) +
                                        "'; allowed: isa=sse2|avx2|avx512, "
                                        "walk=auto|single|packet, flight=1|2|4|8");
        }
    }
    return parsed;
}

}  // namespace sphereflake
