#pragma once
// Every backend by key. An unknown key is an error that lists the known ones.

#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "core/backend.h"

namespace sphereflake {

/// All backends, the default first.
std::span<const BackendInfo> backend_registry();

/// The entry for a spec's key (what precedes any ':'), or nullptr.
const BackendInfo* find_backend(std::string_view spec);

/// A new backend for `spec`; throws std::invalid_argument naming an unknown key (with the
/// known ones) or a bad option (with the allowed ones).
std::unique_ptr<Backend> create_backend(std::string_view spec);

/// The message create_backend() would throw for `spec`, or "" when it is good. Cheap: no
/// backend is built.
std::string check_backend_spec(std::string_view spec);

/// level_error() for `spec` at `level`, naming the backends that do take the level (or
/// saying that none does); "" when `spec` takes it.
std::string level_refusal(std::string_view spec, int level);

/// "key:isa=sse2,walk=single", ...: a spec for every combination of `info`'s variant options
/// (each compiled variant this CPU runs), none for a backend with one variant.
std::vector<std::string> variant_specs(const BackendInfo& info);

/// "a, b, c": the known keys, for error messages.
std::string backend_keys();

/// The fastest layout bit-identical to the oracle (docs/layouts.md).
inline constexpr std::string_view kDefaultBackend = "flake-wide";

}  // namespace sphereflake
