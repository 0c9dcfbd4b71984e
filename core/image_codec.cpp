#include "core/image_codec.h"

#include <dlfcn.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <mutex>
#include <vector>

#include "core/blas_threads.h"
#include "core/memory.h"

namespace sphereflake {
namespace {

namespace fs = std::filesystem;

std::atomic<const ImageCodec*> g_codec{nullptr};
std::atomic<std::uint64_t> g_rss_before{0};
std::atomic<double> g_load_seconds{0};

/// The folder of the file (program or shared object) this code was linked into.
fs::path this_binary_folder() {
    Dl_info info{};
    if (dladdr(reinterpret_cast<void*>(&image_codec), &info) && info.dli_fname &&
        *info.dli_fname) {
        std::error_code error;
        const fs::path path = fs::canonical(info.dli_fname, error);
        if (!error) return path.parent_path();
    }
    std::error_code error;
    const fs::path self = fs::read_symlink("/proc/self/exe", error);
    return error ? fs::path() : self.parent_path();
}

/// Where the module may be, in the order they are tried.
std::vector<fs::path> candidates() {
    std::vector<fs::path> paths;
    if (const char* given = std::getenv("SPHEREFLAKE_IMAGE_MODULE"); given && *given) {
        paths.emplace_back(given);
        return paths;  // asked for this one: no other
    }
    if (const fs::path folder = this_binary_folder(); !folder.empty())
        paths.push_back((folder / SPHEREFLAKE_IMAGE_MODULE_RELATIVE).lexically_normal());
    for (const char* path : {SPHEREFLAKE_IMAGE_MODULE_BUILD, SPHEREFLAKE_IMAGE_MODULE_INSTALL})
        paths.emplace_back(path);
    return paths;
}

/// A hint for a dlopen error: the package of a missing library, or how to build the module.
std::string hint(const std::string& error) {
    if (error.find("libOpenImageIO") != std::string::npos)
        return "; install Debian's libopenimageio2.4 (apt-get install libopenimageio2.4)";
    return "";
}

const ImageCodec* load() {
    std::string tried;
    for (const fs::path& path : candidates()) {
        tried += (tried.empty() ? "" : ", ") + path.string();
        std::error_code error;
        if (!fs::exists(path, error)) continue;
        g_rss_before = peak_resident_bytes();
        const auto start = std::chrono::steady_clock::now();
        void* handle = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
        if (!handle) {
            const std::string why = dlerror();
            throw ImageModuleError("cannot load the image module " + path.string() + ": " +
                                   why + hint(why));
        }
        // OpenImageIO's OpenCV starts OpenBLAS's spinning threads as it loads.
        stop_idle_blas_threads(handle);
        using Entry = const ImageCodec* (*)();
        const auto entry = reinterpret_cast<Entry>(dlsym(handle, kImageCodecEntry));
        const ImageCodec* codec = entry ? entry() : nullptr;
        if (!codec || codec->abi() != kImageCodecAbi)
            throw ImageModuleError("the image module " + path.string() +
                                   " is from another build of sphereflake (rebuild the "
                                   "target sphereflake_image_io)");
        g_load_seconds =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        return codec;  // never closed: its code is in use until the process ends
    }
    throw ImageModuleError("the image module, needed to read or write pictures, is not in " +
                           tried +
                           "; build the target sphereflake_image_io (cmake --build build) "
                           "or set SPHEREFLAKE_IMAGE_MODULE to its file");
}

}  // namespace

const ImageCodec& image_codec() {
    if (const ImageCodec* codec = g_codec.load(std::memory_order_acquire)) return *codec;
    static std::mutex loading;
    const std::lock_guard lock(loading);
    if (!g_codec.load()) g_codec.store(load(), std::memory_order_release);
    return *g_codec.load();
}

bool image_codec_loaded() {
    return g_codec.load() != nullptr;
}

double image_codec_load_seconds() {
    return g_load_seconds.load();
}

std::uint64_t peak_resident_bytes_before_images() {
    return image_codec_loaded() ? g_rss_before.load() : peak_resident_bytes();
}

}  // namespace sphereflake
