#pragma once
// The options after a backend's key ("bvh8:leaf=8,isa=avx2"), split one way for every
// backend: comma-separated words, each "name=value" or a bare "name". An empty word (a
// leading, trailing or doubled comma) and a name given twice are refused here, so that no
// backend silently takes the last of two values or skips a stray comma.

#include <string>
#include <string_view>
#include <vector>

namespace sphereflake {

struct BackendOption {
    std::string name;   ///< before '=' (the whole word for a bare name)
    std::string value;  ///< after '='; "" for a bare name
    std::string word;   ///< as given, for messages
    bool has_value = false;
};

/// Splits `options` of `backend`; throws std::invalid_argument naming the backend, the
/// problem and `allowed` (e.g. "allowed: isa=sse2|avx2|avx512").
std::vector<BackendOption> split_backend_options(std::string_view backend,
                                                 std::string_view options,
                                                 std::string_view allowed);

}  // namespace sphereflake
