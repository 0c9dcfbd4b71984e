#include "backends/registry.h"

#include <vector>

#include "backends/bruteforce/bruteforce.h"
#include "backends/skiparray-2005/skiparray_2005.h"
#include "backends/skiparray/skiparray.h"

namespace sphereflake {
namespace {

template <typename B>
BackendInfo entry(std::string key, std::string description, int max_level,
                  std::string oracle = "") {
    return BackendInfo{std::move(key),
                       std::move(description),
                       max_level,
                       &B::estimate_bytes,
                       [] { return std::make_unique<B>(); },
                       std::move(oracle)};
}

}  // namespace

std::span<const BackendInfo> backend_registry() {
    static const std::vector<BackendInfo> registry = {
        entry<SkipArray>("skiparray",
                         "stackless skip-array walk in float: 16-byte nodes, tight per-depth "
                         "bounds, robust sphere test (default)",
                         kMaxFlakeLevel, "bruteforce"),
        entry<SkipArray2005>("skiparray-2005",
                             "the 2005 program's 72-byte double skip array, bit-exact with "
                             "its pictures",
                             kMaxFlakeLevel, "bruteforce-2005"),
        entry<BruteForceFloat>("bruteforce",
                               "every sphere for every ray, robust float test (oracle; "
                               "levels 1-5)",
                               kBruteForceMaxLevel),
        entry<BruteForce2005>("bruteforce-2005",
                              "every sphere for every ray, 2005 double test (oracle; "
                              "levels 1-5)",
                              kBruteForceMaxLevel),
    };
    return registry;
}

const BackendInfo* find_backend(std::string_view key) {
    for (const BackendInfo& info : backend_registry())
        if (info.key == key) return &info;
    return nullptr;
}

std::string backend_keys() {
    std::string keys;
    for (const BackendInfo& info : backend_registry()) {
        if (!keys.empty()) keys += ", ";
        keys += info.key;
    }
    return keys;
}

}  // namespace sphereflake
