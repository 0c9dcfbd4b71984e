#pragma once
// Helpers shared by the tests: where the reference material is, and rendering by key.

#include <memory>
#include <string>
#include <vector>

#include "core/backend.h"
#include "core/camera.h"
#include "core/image.h"

namespace sphereflake::test {

/// tests/data (the 2005 program's output), or $SPHEREFLAKE_REFERENCE_DIR when set.
std::string reference_dir();

/// A backend from the registry, built at `level` with `placement`.
std::unique_ptr<Backend> build_backend(const std::string& key, int level,
                                       Placement placement = Placement::k2005);

/// The specs forcing each compiled variant of the registry entry `key` (every ISA this CPU
/// runs, each walk where the layout has walks: variant_specs() in backends/registry.h).
std::vector<std::string> variant_specs(const std::string& key);

/// The default view rendered by `key` at `level`.
Image render_with(const std::string& key, int level, const View& view);

/// An image file's grey levels as integers on a scale of `full_scale` (255 for our 8-bit
/// files; 256 for the 2005 files, whose maxval is 256), read through OpenImageIO.
std::vector<int> read_grey_levels(const std::string& path, int full_scale, int* width = nullptr,
                                  int* height = nullptr);

/// A fresh, empty folder under the system temporary folder.
std::string make_temp_dir();

}  // namespace sphereflake::test
