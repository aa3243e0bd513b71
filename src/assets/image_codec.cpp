#include "assets/image_codec.hpp"

#include <stb/stb_image.h>
#include <stb/stb_image_write.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>

namespace proclod::assets {

bool is_jpeg(std::string_view b) {
    return b.size() >= 3 && std::uint8_t(b[0]) == 0xFF && std::uint8_t(b[1]) == 0xD8 && std::uint8_t(b[2]) == 0xFF;
}

bool is_png(std::string_view b) { return b.size() >= 8 && std::memcmp(b.data(), "\x89PNG\r\n\x1a\n", 8) == 0; }

bool decode_image(std::string_view bytes, RgbaImage& out, std::string& why) {
    out = RgbaImage{};
    const bool jpeg = is_jpeg(bytes);
    if (!jpeg && !is_png(bytes)) {
        why = "is not a PNG or JPEG image";
        return false;
    }
    const char* kind = jpeg ? "JPEG" : "PNG";
    if (bytes.size() > std::size_t(std::numeric_limits<int>::max())) {
        why = std::string("is a ") + kind + " image too large to read";
        return false;
    }
    const auto* data = reinterpret_cast<const stbi_uc*>(bytes.data());
    const int len = int(bytes.size());
    int w = 0, h = 0, comp = 0;
    if (!stbi_info_from_memory(data, len, &w, &h, &comp)) {
        const char* reason = stbi_failure_reason();
        why = std::string("is a broken ") + kind + " image" + (reason ? std::string(" (") + reason + ")" : "");
        return false;
    }
    if (w <= 0 || h <= 0 || std::uint64_t(w) * std::uint64_t(h) > kMaxImagePixels) {
        why = std::string("is a ") + kind + " image of " + std::to_string(w) + " x " + std::to_string(h) +
              " pixels, more than the 8192 x 8192 a texture may have";
        return false;
    }
    stbi_uc* pixels = stbi_load_from_memory(data, len, &w, &h, &comp, 4);
    if (!pixels) {
        const char* reason = stbi_failure_reason();
        why = std::string("is a broken ") + kind + " image" + (reason ? std::string(" (") + reason + ")" : "");
        return false;
    }
    out.width = w;
    out.height = h;
    out.had_alpha = comp == 2 || comp == 4;
    out.rgba.assign(pixels, pixels + std::size_t(w) * std::size_t(h) * 4);
    stbi_image_free(pixels);
    return true;
}

namespace {

void append_bytes(void* context, void* data, int size) {
    auto* s = static_cast<std::string*>(context);
    s->append(static_cast<const char*>(data), std::size_t(size));
}

}  // namespace

std::string encode_png(const RgbaImage& image) {
    if (image.empty() || image.rgba.size() != std::size_t(image.width) * std::size_t(image.height) * 4) return {};
    std::string out;
    if (!stbi_write_png_to_func(append_bytes, &out, image.width, image.height, 4, image.rgba.data(), image.width * 4))
        return {};
    return out;
}

std::string encode_jpeg(const RgbaImage& image, int quality) {
    if (image.empty() || image.rgba.size() != std::size_t(image.width) * std::size_t(image.height) * 4) return {};
    std::vector<std::uint8_t> rgb;
    rgb.reserve(std::size_t(image.width) * std::size_t(image.height) * 3);
    for (std::size_t i = 0; i < image.rgba.size(); i += 4) rgb.insert(rgb.end(), {image.rgba[i], image.rgba[i + 1], image.rgba[i + 2]});
    std::string out;
    if (!stbi_write_jpg_to_func(append_bytes, &out, image.width, image.height, 3, rgb.data(), std::clamp(quality, 1, 100)))
        return {};
    return out;
}

RgbaImage with_opacity(const RgbaImage& color, const RgbaImage& opacity) {
    RgbaImage out = color;
    if (out.empty()) {
        out.width = opacity.width;
        out.height = opacity.height;
        out.rgba.assign(std::size_t(out.width) * std::size_t(out.height) * 4, 255);
    }
    if (opacity.empty()) return out;
    out.had_alpha = true;
    for (int y = 0; y < out.height; ++y) {
        // The texel centre's texture coordinate, in the opacity map.
        const int oy = std::min(opacity.height - 1, int((y + 0.5) * opacity.height / out.height));
        for (int x = 0; x < out.width; ++x) {
            const int ox = std::min(opacity.width - 1, int((x + 0.5) * opacity.width / out.width));
            const std::uint8_t* o = &opacity.rgba[(std::size_t(oy) * std::size_t(opacity.width) + std::size_t(ox)) * 4];
            const double a = opacity.had_alpha ? o[3] / 255.0 : (0.299 * o[0] + 0.587 * o[1] + 0.114 * o[2]) / 255.0;
            std::uint8_t& dst = out.rgba[(std::size_t(y) * std::size_t(out.width) + std::size_t(x)) * 4 + 3];
            dst = std::uint8_t(std::lround(std::clamp(dst * a, 0.0, 255.0)));
        }
    }
    return out;
}

}  // namespace proclod::assets
