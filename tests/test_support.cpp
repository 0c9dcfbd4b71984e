#include "tests/test_support.h"

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <stdexcept>

#include "core/image_io.h"

#include "backends/registry.h"
#include "core/renderer.h"

namespace sphereflake::test {

std::string reference_dir() {
    if (const char* dir = std::getenv("SPHEREFLAKE_REFERENCE_DIR")) return dir;
    return SPHEREFLAKE_REFERENCE_DIR;
}

std::unique_ptr<Backend> build_backend(const std::string& key, int level, Placement placement) {
    std::unique_ptr<Backend> backend = create_backend(key);
    backend->build(level, placement);
    return backend;
}

std::vector<std::string> variant_specs(const std::string& key) {
    const BackendInfo* info = find_backend(key);
    if (!info) throw std::invalid_argument("no backend '" + key + "'");
    return sphereflake::variant_specs(*info);
}

Image render_with(const std::string& key, int level, const View& view) {
    return render(*build_backend(key, level), view).image;
}

std::vector<int> read_grey_levels(const std::string& path, int full_scale, int* width,
                                  int* height) {
    const PixelFile file = read_pixel_file(path);
    if (width) *width = file.width;
    if (height) *height = file.height;
    std::vector<float> pixels(static_cast<std::size_t>(file.width) * file.height);
    for (std::size_t i = 0; i < pixels.size(); ++i)
        pixels[i] = file.values[i * static_cast<std::size_t>(file.channels)];
    // OpenImageIO hands back value / full scale, after a round trip through its own integer
    // type; rounding recovers the integer exactly.
    std::vector<int> levels(pixels.size());
    for (std::size_t i = 0; i < pixels.size(); ++i)
        levels[i] = static_cast<int>(std::lround(pixels[i] * full_scale));
    return levels;
}

std::string make_temp_dir() {
    std::string pattern =
        (std::filesystem::temp_directory_path() / "sphereflake-test-XXXXXX").string();
    if (!mkdtemp(pattern.data())) throw std::runtime_error("mkdtemp failed");
    return pattern;
}

}  // namespace sphereflake::test
