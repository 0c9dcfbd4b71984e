// sphereflake export: a scene as an NFF file (core/nff_export.h), written like every other
// output: complete or not at all.

#include <sys/statvfs.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>

#include "cli/commands.h"
#include "cli/exit_codes.h"
#include "cli/format.h"
#include "core/atomic_file.h"
#include "core/flake.h"
#include "core/nff_export.h"

namespace sphereflake::cli {
namespace {

/// The free bytes of the file system that holds `path`'s folder, if it can be asked.
std::optional<std::uint64_t> free_bytes_beside(const std::string& path) {
    std::filesystem::path folder = std::filesystem::path(path).parent_path();
    if (folder.empty()) folder = ".";
    struct statvfs fs {};
    if (statvfs(folder.c_str(), &fs) != 0) return std::nullopt;
    return static_cast<std::uint64_t>(fs.f_bavail) * fs.f_frsize;
}

}  // namespace

int run_export(ExportOptions& o) {
    if (o.level == 0) o.level = find_scene(o.scene)->default_level;
    const Scene& scene = *find_scene(o.scene);
    if (o.output.size() < 5 || o.output.compare(o.output.size() - 4, 4, ".nff") != 0)
        throw UsageError("-o: must name a .nff file, got '" + o.output + "'");
    OutputFiles files;
    files.add("-o", o.output);
    // Refused before a byte is written: a file that cannot fit would only be removed again.
    const std::uint64_t bound = nff_size_bound(o.level);
    if (const auto free = free_bytes_beside(o.output); free && bound > *free)
        throw RuntimeFailure("-o: the level " + std::to_string(o.level) +
                             " NFF file may take up to " + format_bytes(bound) + ", and " +
                             o.output + "'s file system has " + format_bytes(*free) +
                             " free; choose a lower --level or another place");
    files.write(o.output, [&](const std::string& temporary) {
        std::FILE* out = std::fopen(temporary.c_str(), "w");
        if (!out) throw std::runtime_error(std::strerror(errno));
        const bool written = write_nff(out, scene, o.level);
        const int error = errno;
        const bool closed = std::fclose(out) == 0;
        if (!written || !closed)
            throw std::runtime_error(std::strerror(written ? errno : error));
    });
    files.commit();
    if (!o.quiet)
        std::printf("sphereflake export: scene %s, level %d, %s spheres, wrote %s\n",
                    o.scene.c_str(), o.level, format_count(flake_sphere_count(o.level)).c_str(),
                    o.output.c_str());
    return kExitOk;
}

}  // namespace sphereflake::cli
