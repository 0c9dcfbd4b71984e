// The image module's one exported symbol: the ImageCodec the program loads
// (core/image_codec.h).

#include "core/image_module/oiio_module.h"

namespace sphereflake {
namespace {

class OiioCodec final : public ImageCodec {
  public:
    int abi() const override { return kImageCodecAbi; }
    void write_picture(const Image& image, const std::string& target,
                       const std::string& temporary) const override {
        oiio::write_picture(image, target, temporary);
    }
    PixelFile read(const std::string& path, std::uint64_t max_bytes) const override {
        return oiio::read(path, max_bytes);
    }
    ImageDifference compare(const PixelFile& a, const PixelFile& b,
                            const Tolerance& tolerance) const override {
        return oiio::compare(a, b, tolerance);
    }
    void write_difference(const PixelFile& a, const PixelFile& b, const std::string& target,
                          const std::string& temporary) const override {
        oiio::write_difference(a, b, target, temporary);
    }
    void write_cost_png(std::span<const CostPicture> panels, int pad,
                        const std::string& temporary) const override {
        oiio::write_cost_png(panels, pad, temporary);
    }
    void write_cost_exr(const CostPicture& panel, const std::string& unit,
                        const std::string& temporary) const override {
        oiio::write_cost_exr(panel, unit, temporary);
    }
};

}  // namespace
}  // namespace sphereflake

extern "C" __attribute__((visibility("default"))) const sphereflake::ImageCodec*
sphereflake_image_codec_1() {
    static const sphereflake::OiioCodec codec;
    return &codec;
}
