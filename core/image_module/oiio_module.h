#pragma once
// The image module's parts (core/image_codec.h is its interface), the only code of the
// project that includes OpenImageIO.

#include <span>
#include <string>

#include <OpenImageIO/imagebuf.h>

#include "core/image_codec.h"

namespace sphereflake::oiio {

void write_picture(const Image& image, const std::string& target, const std::string& temporary);
PixelFile read(const std::string& path, std::uint64_t max_bytes);

ImageDifference compare(const PixelFile& a, const PixelFile& b, const Tolerance& tolerance);
void write_difference(const PixelFile& a, const PixelFile& b, const std::string& target,
                      const std::string& temporary);

void write_cost_png(std::span<const CostPicture> panels, int pad, const std::string& temporary);
void write_cost_exr(const CostPicture& panel, const std::string& unit,
                    const std::string& temporary);

/// Writes `buffer` to `path` as `type` (in the format `format` names, or the path's);
/// throws ImageFileError with the library's reason.
void save(const OIIO::ImageBuf& buffer, const std::string& path, OIIO::TypeDesc type,
          const std::string& format = "");

}  // namespace sphereflake::oiio
