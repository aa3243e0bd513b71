// Texture images in memory: PNG and JPEG decoding to 8-bit RGBA, PNG
// encoding, and the combination of a colour map with an opacity map into one
// RGBA image (glTF has no opacity slot: CGA's opacitymap is the base colour
// texture's alpha, as the CGA reference's material table maps it). Through
// stb_image / stb_image_write (public domain). Inputs are untrusted (files the
// rules name), so sizes are checked before anything is decoded.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace proclod::assets {

/// 8-bit RGBA pixels, rows from the top.
struct RgbaImage {
    int width = 0, height = 0;
    std::vector<std::uint8_t> rgba;
    /// Whether the encoded image had an alpha channel (or a grey + alpha one).
    bool had_alpha = false;
    bool empty() const { return width <= 0 || height <= 0; }
};

/// Images larger than this many pixels are refused (an 8192 x 8192 map).
inline constexpr std::uint64_t kMaxImagePixels = 8192ull * 8192ull;

/// Whether `bytes` start like a JPEG (FF D8 FF) or PNG file.
bool is_jpeg(std::string_view bytes);
bool is_png(std::string_view bytes);

/// Decodes a PNG or JPEG image; false with `why` set ("is not a PNG or JPEG
/// image", "is a broken JPEG image: ...", "is larger than ...") otherwise.
bool decode_image(std::string_view bytes, RgbaImage& out, std::string& why);

/// The PNG encoding of `image` (empty when it is empty or inconsistent).
std::string encode_png(const RgbaImage& image);

/// The baseline JPEG encoding of `image`'s colour (alpha dropped) at
/// `quality` 1..100 (empty when the image is empty or inconsistent).
std::string encode_jpeg(const RgbaImage& image, int quality = 95);

/// `color` (may be empty: white) with its alpha multiplied by `opacity`'s
/// value at the same place: the opacity map's alpha channel when it has one,
/// else its luminance (CCIR 601: 0.299 R + 0.587 G + 0.114 B). Maps of
/// different sizes are matched by their texture coordinates (nearest
/// texel of the opacity map); the result has the colour map's size (the
/// opacity map's without one).
RgbaImage with_opacity(const RgbaImage& color, const RgbaImage& opacity);

}  // namespace proclod::assets
