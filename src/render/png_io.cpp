// PNG files through libspng: 8-bit RGBA out, any PNG in (converted to RGBA8).
// Inputs are untrusted (texture files named by rules), so sizes are capped
// before anything is allocated and every libspng error becomes a message.
#include "proclod/io.hpp"
#include "core/files.hpp"
#include "proclod/render.hpp"

#include <spng.h>

#include <cstdio>
#include <cstdlib>
#include <limits>
#include <memory>

namespace proclod {

namespace {

struct SpngDeleter {
    void operator()(spng_ctx* ctx) const { spng_ctx_free(ctx); }
};
using SpngPtr = std::unique_ptr<spng_ctx, SpngDeleter>;

void set_error(std::string* error, std::string message) {
    if (error) *error = std::move(message);
}

std::string spng_message(const char* what, int err) { return std::string(what) + ": " + spng_strerror(err); }

// The compressed image in `ctx`'s buffer, taken over as a std::string.
std::string take_png_buffer(spng_ctx* ctx, std::string* error) {
    std::size_t len = 0;
    int err = 0;
    void* buf = spng_get_png_buffer(ctx, &len, &err);
    if (!buf) {
        set_error(error, spng_message("PNG encoding", err));
        return {};
    }
    std::string out(static_cast<const char*>(buf), len);
    std::free(buf);
    return out;
}

}  // namespace

std::string encode_png(const Image& image, std::string* error) {
    const std::size_t bytes = std::size_t(image.width) * std::size_t(image.height) * 4;
    if (image.empty() || image.rgba.size() != bytes) {
        set_error(error, "cannot encode an empty or inconsistent image as PNG");
        return {};
    }
    SpngPtr ctx(spng_ctx_new(SPNG_CTX_ENCODER));
    if (!ctx) {
        set_error(error, "PNG encoding: out of memory");
        return {};
    }
    spng_set_option(ctx.get(), SPNG_ENCODE_TO_BUFFER, 1);
    spng_ihdr ihdr{};
    ihdr.width = std::uint32_t(image.width);
    ihdr.height = std::uint32_t(image.height);
    ihdr.bit_depth = 8;
    ihdr.color_type = SPNG_COLOR_TYPE_TRUECOLOR_ALPHA;
    int err = spng_set_ihdr(ctx.get(), &ihdr);
    if (!err) err = spng_encode_image(ctx.get(), image.rgba.data(), bytes, SPNG_FMT_PNG, SPNG_ENCODE_FINALIZE);
    if (err) {
        set_error(error, spng_message("PNG encoding", err));
        return {};
    }
    return take_png_buffer(ctx.get(), error);
}

Image decode_png(std::string_view bytes, std::string* error) {
    SpngPtr ctx(spng_ctx_new(0));
    if (!ctx) {
        set_error(error, "PNG decoding: out of memory");
        return {};
    }
    // Ancillary chunks are not needed; cap them so a hostile file cannot
    // make libspng buffer much (its defaults allow gigabytes).
    spng_set_chunk_limits(ctx.get(), 1u << 24, 1u << 26);
    spng_set_image_limits(ctx.get(), kMaxPngSide, kMaxPngSide);
    int err = spng_set_png_buffer(ctx.get(), bytes.data(), bytes.size());
    spng_ihdr ihdr{};
    if (!err) err = spng_get_ihdr(ctx.get(), &ihdr);
    std::size_t size = 0;
    if (!err) err = spng_decoded_image_size(ctx.get(), SPNG_FMT_RGBA8, &size);
    if (err) {
        set_error(error, spng_message("not a readable PNG", err));
        return {};
    }
    Image out;
    out.rgba.resize(size);
    err = spng_decode_image(ctx.get(), out.rgba.data(), size, SPNG_FMT_RGBA8, SPNG_DECODE_TRNS);
    if (err) {
        set_error(error, spng_message("corrupt PNG", err));
        return {};
    }
    out.width = int(ihdr.width);
    out.height = int(ihdr.height);
    return out;
}

Image read_png(const std::string& path, std::string* error) {
    // A regular file of at most 256 MiB only: a FIFO or device in its place
    // (an impostor in the cache, a texture) is refused, not waited on.
    InputReadOptions read;
    read.max_bytes = kMaxPngFileBytes;
    read.limit_name = "PNG size limit";
    read.raise_with = nullptr;
    std::string bytes, failure;
    if (const InputStatus status = read_input_file(path, bytes, failure, read); status != InputStatus::Ok) {
        set_error(error, status == InputStatus::TooLarge ? "'" + path + "' is larger than 256 MiB; refusing to read it as a PNG"
                                                         : "'" + path + "' " + failure);
        return {};
    }
    std::string why;
    Image image = decode_png(bytes, &why);
    if (image.empty()) set_error(error, "'" + path + "': " + why);
    return image;
}

bool write_png(const Image& image, const std::string& path, Diagnostics& diags) {
    std::string why;
    const std::string bytes = encode_png(image, &why);
    if (bytes.empty()) {
        diags.error({}, "cannot write '" + path + "': " + why);
        return false;
    }
    return write_file_atomic(path, bytes, diags);
}

}  // namespace proclod
