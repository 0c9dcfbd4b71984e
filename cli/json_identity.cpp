#include "cli/json_identity.h"

#include "commit_stamp.h"
#include "sphereflake_version.h"

namespace sphereflake::cli {

nlohmann::ordered_json json_identity(const char* schema) {
    return {{"schema", schema},
            {"program", "sphereflake"},
            {"version", SPHEREFLAKE_VERSION},
            {"commit", SPHEREFLAKE_COMMIT}};
}

std::string json_isa(std::string_view spec, const std::string& isa) {
    if (!isa.empty()) return isa;
    return spec.rfind("embree", 0) == 0 ? "embree" : "build";
}

}  // namespace sphereflake::cli
