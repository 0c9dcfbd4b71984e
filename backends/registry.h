#pragma once
// Every backend by key. An unknown key is an error that lists the known ones.

#include <span>
#include <string>
#include <string_view>

#include "core/backend.h"

namespace sphereflake {

/// All backends, the default first.
std::span<const BackendInfo> backend_registry();

/// The entry for `key`, or nullptr.
const BackendInfo* find_backend(std::string_view key);

/// "a, b, c": the known keys, for error messages.
std::string backend_keys();

inline constexpr std::string_view kDefaultBackend = "skiparray";

}  // namespace sphereflake
