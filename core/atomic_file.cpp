#include "core/atomic_file.h"

#include <unistd.h>

#include <atomic>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <system_error>

namespace sphereflake {
namespace {

namespace fs = std::filesystem;

/// Removes a temporary file unless it was renamed into place.
struct TemporaryFile {
    fs::path path;
    bool kept = false;
    ~TemporaryFile() {
        std::error_code ignored;
        if (!kept) fs::remove(path, ignored);
    }
};

fs::path temporary_beside(const fs::path& target) {
    static std::atomic<unsigned> counter{0};
    const std::string unique = std::to_string(::getpid()) + "-" + std::to_string(counter++);
    return target.parent_path() /
           ("." + target.stem().string() + ".tmp" + unique + target.extension().string());
}

}  // namespace

void replace_file(const std::string& target,
                  const std::function<void(const std::string& temporary)>& write) {
    TemporaryFile temporary{temporary_beside(target)};
    write(temporary.path.string());
    std::error_code error;
    fs::rename(temporary.path, target, error);
    if (error) throw std::runtime_error("cannot write '" + target + "': " + error.message());
    temporary.kept = true;
}

void replace_file_with_text(const std::string& target, const std::string& content) {
    replace_file(target, [&](const std::string& temporary) {
        std::ofstream out(temporary, std::ios::binary);
        out << content;
        out.close();
        if (!out) throw std::runtime_error("cannot write '" + target + "'");
    });
}

}  // namespace sphereflake
