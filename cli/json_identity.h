#pragma once
// What every JSON the program writes starts with: which document it is (its schema and
// version) and which program wrote it (version, commit). docs/json.md lists the documents.

#include <string>
#include <string_view>

#include <nlohmann/json.hpp>

namespace sphereflake::cli {

/// `render --stats`: one render (or cost picture) and its structure.
inline constexpr const char* kRenderStatsSchema = "sphereflake.render-stats/1";
/// `compare --json`: one view rendered by several backends, compared to the first.
inline constexpr const char* kCompareSchema = "sphereflake.compare/1";

/// {"schema": schema, "program": "sphereflake", "version": ..., "commit": ...}.
nlohmann::ordered_json json_identity(const char* schema);

/// A backend's "isa" in a JSON: the ISA its walk ran (sse2, avx2, avx512), "embree" where
/// Embree picks its own kernels at run time, "build" for code compiled once with the build's
/// flags (skiparray-2005, the brute-force oracles). `isa` is Backend::isa().
std::string json_isa(std::string_view spec, const std::string& isa);

}  // namespace sphereflake::cli
