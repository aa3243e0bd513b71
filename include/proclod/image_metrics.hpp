// Image-fidelity measures for comparing a full-detail render with a LoD render
// taken from the same camera: PSNR, SSIM, coverage IoU, mean absolute
// difference, and an amplified difference picture for debugging.
//
// All functions take two proclod::Image (8-bit RGBA, rows top to bottom) and
// never abort. Two images are *comparable* when they have the same width and
// height and each buffer holds exactly width * height * 4 bytes. For images
// that are not comparable, every scalar measure returns NaN (quiet_NaN) and
// diff_image returns an empty Image; check with images_comparable() first if
// the caller needs to tell a mismatch from a bad comparison. They keep no
// state: any number may run at once (ssim runs in parallel itself).
#pragma once

#include "proclod/image.hpp"

#include <cstdint>

namespace proclod {

/// True when `a` and `b` have the same width and height (>= 0) and both
/// buffers hold exactly width * height * 4 bytes. 0 x 0 images are comparable.
bool images_comparable(const Image& a, const Image& b);

/// Peak signal-to-noise ratio in dB over the RGB channels (alpha ignored):
///   MSE  = sum over all pixels and R, G, B of (a - b)^2 / (3 * width * height)
///   PSNR = 10 * log10(255^2 / MSE)
/// Returns +infinity when the RGB values are identical (MSE = 0), NaN when the
/// images are not comparable or have no pixels. Symmetric in a and b.
double psnr(const Image& a, const Image& b);

/// Mean structural similarity (Wang, Bovik, Sheikh, Simoncelli, "Image
/// quality assessment: from error visibility to structural similarity",
/// IEEE TIP 2004) on luminance Y = 0.299 R + 0.587 G + 0.114 B (Rec. 601 luma
/// of the 8-bit values, alpha ignored), with an 11 x 11 Gaussian window of
/// sigma 1.5 (normalised to sum 1), K1 = 0.01, K2 = 0.03, L = 255:
///   SSIM = (2 mu_a mu_b + C1)(2 sigma_ab + C2)
///        / ((mu_a^2 + mu_b^2 + C1)(sigma_a^2 + sigma_b^2 + C2)),
///   C1 = (K1 L)^2, C2 = (K2 L)^2.
/// The mean is taken over the 'valid' region only: windows lying fully inside
/// the image, i.e. (width - 10) x (height - 10) window positions; there is no
/// padding. Images smaller than the window (width < 11 or height < 11) get
/// the same formula evaluated once with a single window covering the whole
/// image with uniform weights (global means, variances and covariance).
/// Returns a value in [-1, 1]; exactly 1 for identical luminance; NaN when the
/// images are not comparable or have no pixels. Symmetric in a and b.
/// Cost: O(width * height * 11) (separable filtering of the five moment
/// images, processed in strips with a rolling row buffer).
double ssim(const Image& a, const Image& b);

/// How coverage_iou decides that a pixel is covered (shows geometry).
struct CoverageOptions {
    enum class Mode {
        Alpha,       ///< covered when alpha > alpha_threshold (transparent backgrounds)
        Background,  ///< covered when some RGB channel differs from `background` by more than `tolerance`
    };
    Mode mode = Mode::Alpha;
    std::uint8_t alpha_threshold = 0;           ///< Alpha mode: covered iff alpha > this
    std::uint8_t background[3] = {0, 0, 0};     ///< Background mode: background RGB
    int tolerance = 0;                          ///< Background mode: max |channel - background| still background

    /// Covered iff alpha > threshold (the default mode).
    static CoverageOptions by_alpha(std::uint8_t threshold = 0) {
        CoverageOptions o;
        o.mode = Mode::Alpha;
        o.alpha_threshold = threshold;
        return o;
    }
    /// Covered iff max(|R - r|, |G - g|, |B - b|) > tolerance.
    static CoverageOptions by_background(std::uint8_t r, std::uint8_t g, std::uint8_t b, int tolerance = 0) {
        CoverageOptions o;
        o.mode = Mode::Background;
        o.background[0] = r;
        o.background[1] = g;
        o.background[2] = b;
        o.tolerance = tolerance;
        return o;
    }
};

/// Intersection over union of the coverage masks of `a` and `b` (see
/// CoverageOptions; default: alpha > 0): |A intersect B| / |A union B|, in
/// [0, 1]. Returns 1 when both masks are empty (including 0 x 0 images), NaN
/// when the images are not comparable.
double coverage_iou(const Image& a, const Image& b, const CoverageOptions& options = {});

/// All measures of one comparison. Every field is NaN when the images are not
/// comparable; for 0 x 0 images coverage_iou is 1 and the others are NaN.
struct ImageDiff {
    double psnr = 0.0;           ///< dB, see psnr(); +inf for identical RGB
    double ssim = 0.0;           ///< see ssim()
    double coverage_iou = 0.0;   ///< see coverage_iou()
    double mean_abs_diff = 0.0;  ///< mean |a - b| over all pixels and R, G, B, in 8-bit units [0, 255]
};

/// Computes psnr, ssim, coverage_iou (with `coverage`) and the mean absolute
/// RGB difference of `a` and `b`.
ImageDiff compare_images(const Image& a, const Image& b, const CoverageOptions& coverage = {});

/// Debugging picture: per pixel and RGB channel min(255, 4 * |a - b|), alpha
/// 255 (opaque). Same size as the inputs; an empty Image (0 x 0) when the
/// images are not comparable.
Image diff_image(const Image& a, const Image& b);

}  // namespace proclod
