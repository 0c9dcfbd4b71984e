#include "core/image_io.h"

#include "core/atomic_file.h"
#include "core/image_codec.h"

namespace sphereflake {

void check_image_path(const std::string& path) {
    if (!has_image_extension(path))
        throw ImageFileError("unknown image extension in '" + path +
                             "'; allowed: " + image_extensions());
    if (const std::string problem = output_target_problem(path); !problem.empty())
        throw ImageFileError(problem);
}

PixelFile read_pixel_file(const std::string& path, std::uint64_t max_bytes) {
    return image_codec().read(path, max_bytes);
}

void verify_image_file(const std::string& path, int width, int height) {
    // Every pixel is decoded: a file cut short by a full disk fails here, whichever
    // library wrote it and whether or not it reported the short write.
    PixelFile file;
    try {
        file = read_pixel_file(path);
    } catch (const std::exception& e) {
        throw std::runtime_error(std::string("cannot read it back: ") + e.what());
    }
    if (file.width != width || file.height != height)
        throw std::runtime_error("cannot read it back: it reads as " +
                                 std::to_string(file.width) + "x" +
                                 std::to_string(file.height));
}

void write_image(OutputFiles& files, const Image& image, const std::string& path) {
    files.write(
        path,
        [&](const std::string& temporary) {
            image_codec().write_picture(image, path, temporary);
        },
        [&](const std::string& temporary) {
            verify_image_file(temporary, image.width, image.height);
        });
}

void write_image(const Image& image, const std::string& path) {
    check_image_path(path);
    try {
        OutputFiles files;
        files.add("output", path);
        write_image(files, image, path);
        files.commit();
    } catch (const std::exception& e) {
        throw ImageFileError(e.what());
    }
}

}  // namespace sphereflake
