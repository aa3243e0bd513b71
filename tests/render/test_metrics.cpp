// Tests for the image-fidelity measures (src/render/metrics.cpp). Expected
// values come from the definitions: PSNR from the count and size of the
// changed values, SSIM of constant images from the closed form
// (2 mu_a mu_b + C1) / (mu_a^2 + mu_b^2 + C1), SSIM of tiny images from
// hand-computed global moments, SSIM of general images from a direct
// (non-separable, 121-tap) reference written here, IoU from rectangle areas.
#include "proclod/image_metrics.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <random>

namespace {

using proclod::CoverageOptions;
using proclod::Image;

constexpr double kC1 = 6.5025;   // (0.01 * 255)^2
constexpr double kC2 = 58.5225;  // (0.03 * 255)^2

Image make_image(int w, int h, std::uint8_t r, std::uint8_t g, std::uint8_t b, std::uint8_t a = 255) {
    Image img;
    img.width = w;
    img.height = h;
    img.rgba.resize(std::size_t(w) * std::size_t(h) * 4);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            std::uint8_t* p = img.at(x, y);
            p[0] = r;
            p[1] = g;
            p[2] = b;
            p[3] = a;
        }
    return img;
}

/// A smooth colour pattern with values in [20, 220], so +-d stays in range.
Image pattern(int w, int h) {
    Image img = make_image(w, h, 0, 0, 0);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            std::uint8_t* p = img.at(x, y);
            p[0] = std::uint8_t(20 + (x * 7 + y * 3) % 200);
            p[1] = std::uint8_t(120 + 100 * std::sin(0.3 * x) * std::cos(0.2 * y));
            p[2] = std::uint8_t(20 + (x * y) % 200);
        }
    return img;
}

Image random_image(int w, int h, unsigned seed) {
    Image img = make_image(w, h, 0, 0, 0);
    std::mt19937 rng(seed);
    std::uniform_int_distribution<int> dist(0, 255);
    for (std::uint8_t& v : img.rgba) v = std::uint8_t(dist(rng));
    return img;
}

/// `img` plus uniform noise in [-amp, amp] on R, G, B, clamped.
Image add_noise(const Image& img, int amp, unsigned seed) {
    Image out = img;
    std::mt19937 rng(seed);
    std::uniform_int_distribution<int> dist(-amp, amp);
    for (std::size_t i = 0; i < out.rgba.size(); ++i) {
        if (i % 4 == 3) continue;
        int v = int(out.rgba[i]) + dist(rng);
        out.rgba[i] = std::uint8_t(v < 0 ? 0 : (v > 255 ? 255 : v));
    }
    return out;
}

double luma_of(std::uint8_t r, std::uint8_t g, std::uint8_t b) { return 0.299 * r + 0.587 * g + 0.114 * b; }

/// Reference SSIM: for every window position fully inside the image, the 2D
/// Gaussian-weighted moments summed directly over the 121 pixels.
double reference_ssim(const Image& a, const Image& b) {
    double g[11], gs = 0.0;
    for (int k = 0; k < 11; ++k) {
        g[k] = std::exp(-double((k - 5) * (k - 5)) / (2.0 * 1.5 * 1.5));
        gs += g[k];
    }
    double total = 0.0;
    int count = 0;
    for (int y0 = 0; y0 + 11 <= a.height; ++y0)
        for (int x0 = 0; x0 + 11 <= a.width; ++x0) {
            double ma = 0, mb = 0, saa = 0, sbb = 0, sab = 0;
            for (int j = 0; j < 11; ++j)
                for (int i = 0; i < 11; ++i) {
                    const double wgt = g[i] * g[j] / (gs * gs);
                    const std::uint8_t* pa = a.at(x0 + i, y0 + j);
                    const std::uint8_t* pb = b.at(x0 + i, y0 + j);
                    const double ya = luma_of(pa[0], pa[1], pa[2]);
                    const double yb = luma_of(pb[0], pb[1], pb[2]);
                    ma += wgt * ya;
                    mb += wgt * yb;
                    saa += wgt * ya * ya;
                    sbb += wgt * yb * yb;
                    sab += wgt * ya * yb;
                }
            const double va = saa - ma * ma, vb = sbb - mb * mb, cab = sab - ma * mb;
            total += ((2 * ma * mb + kC1) * (2 * cab + kC2)) / ((ma * ma + mb * mb + kC1) * (va + vb + kC2));
            ++count;
        }
    return total / count;
}

// --- PSNR -------------------------------------------------------------------

TEST(MetricsPsnr, IdenticalIsPlusInfinity) {
    const Image a = pattern(31, 17);
    const double p = proclod::psnr(a, a);
    EXPECT_TRUE(std::isinf(p));
    EXPECT_GT(p, 0.0);
}

TEST(MetricsPsnr, AlphaIsIgnored) {
    const Image a = pattern(12, 9);
    Image b = a;
    for (int x = 0; x < 12; ++x) b.at(x, 3)[3] = 0;
    EXPECT_TRUE(std::isinf(proclod::psnr(a, b)));
}

TEST(MetricsPsnr, KPixelsChangedByDInOneChannel) {
    const int w = 37, h = 23, k = 5, d = 7;
    const Image a = pattern(w, h);
    Image b = a;
    const int xs[k] = {0, 36, 10, 20, 5};
    const int ys[k] = {0, 22, 11, 3, 17};
    for (int i = 0; i < k; ++i) b.at(xs[i], ys[i])[1] = std::uint8_t(b.at(xs[i], ys[i])[1] + d);
    const double n = double(w) * h;
    const double expected = 10.0 * std::log10(255.0 * 255.0 / (double(k) * d * d / (3.0 * n)));
    EXPECT_NEAR(proclod::psnr(a, b), expected, 1e-9);
    EXPECT_NEAR(proclod::psnr(b, a), expected, 1e-9);

    // Mean absolute difference of the same change: k * d / (3 N).
    EXPECT_NEAR(proclod::compare_images(a, b).mean_abs_diff, double(k) * d / (3.0 * n), 1e-12);
}

TEST(MetricsPsnr, OneChannelFullRangeOnSinglePixel) {
    // 1 x 1, R differs by 255: MSE = 255^2 / 3, PSNR = 10 log10(3).
    const Image a = make_image(1, 1, 0, 0, 0);
    const Image b = make_image(1, 1, 255, 0, 0);
    EXPECT_NEAR(proclod::psnr(a, b), 10.0 * std::log10(3.0), 1e-12);
}

TEST(MetricsPsnr, Symmetric) {
    const Image a = random_image(40, 30, 1);
    const Image b = random_image(40, 30, 2);
    EXPECT_EQ(proclod::psnr(a, b), proclod::psnr(b, a));
    EXPECT_TRUE(std::isfinite(proclod::psnr(a, b)));
}

// --- SSIM -------------------------------------------------------------------

TEST(MetricsSsim, IdenticalIsExactlyOne) {
    const Image a = random_image(64, 48, 3);
    EXPECT_NEAR(proclod::ssim(a, a), 1.0, 1e-12);
    const Image p = pattern(200, 150);  // several strips
    EXPECT_NEAR(proclod::ssim(p, p), 1.0, 1e-12);
}

TEST(MetricsSsim, ConstantImagesMatchClosedForm) {
    // Constant windows: all variances and the covariance vanish, so
    // SSIM = (2 mu_a mu_b + C1) / (mu_a^2 + mu_b^2 + C1).
    struct Case {
        std::uint8_t ra, ga, ba, rb, gb, bb;
    };
    const Case cases[] = {{100, 100, 100, 130, 130, 130}, {200, 10, 50, 30, 90, 250}, {0, 0, 0, 255, 255, 255}};
    for (const Case& c : cases) {
        const Image a = make_image(25, 19, c.ra, c.ga, c.ba);
        const Image b = make_image(25, 19, c.rb, c.gb, c.bb);
        const double ma = luma_of(c.ra, c.ga, c.ba), mb = luma_of(c.rb, c.gb, c.bb);
        const double expected = (2 * ma * mb + kC1) / (ma * ma + mb * mb + kC1);
        EXPECT_NEAR(proclod::ssim(a, b), expected, 1e-9);
    }
    // Black vs white: (C1) / (255^2 + C1) by hand.
    EXPECT_NEAR(proclod::ssim(make_image(11, 11, 0, 0, 0), make_image(11, 11, 255, 255, 255)),
                kC1 / (65025.0 + kC1), 1e-9);
}

TEST(MetricsSsim, AlphaIsIgnored) {
    const Image a = pattern(30, 30);
    Image b = a;
    for (std::size_t i = 3; i < b.rgba.size(); i += 4) b.rgba[i] = 7;
    EXPECT_NEAR(proclod::ssim(a, b), 1.0, 1e-12);
}

TEST(MetricsSsim, DropsWithNoiseAndIsSymmetric) {
    const Image a = pattern(120, 90);
    const Image weak = add_noise(a, 8, 11);
    const Image strong = add_noise(a, 40, 12);
    const double s_weak = proclod::ssim(a, weak);
    const double s_strong = proclod::ssim(a, strong);
    EXPECT_LT(s_weak, 1.0);
    EXPECT_LT(s_strong, s_weak);
    EXPECT_GT(s_strong, -1.0);
    EXPECT_NEAR(proclod::ssim(weak, a), s_weak, 1e-12);
    EXPECT_NEAR(proclod::ssim(strong, a), s_strong, 1e-12);
}

TEST(MetricsSsim, MatchesDirectWindowedReference) {
    // Exactly one window (11 x 11), a small image, and one taller than a
    // strip of 64 output rows (strip boundaries).
    const int sizes[][2] = {{11, 11}, {30, 20}, {23, 150}};
    unsigned seed = 20;
    for (const auto& s : sizes) {
        const Image a = random_image(s[0], s[1], seed++);
        const Image b = add_noise(a, 60, seed++);
        EXPECT_NEAR(proclod::ssim(a, b), reference_ssim(a, b), 1e-9) << s[0] << "x" << s[1];
        const Image c = random_image(s[0], s[1], seed++);
        EXPECT_NEAR(proclod::ssim(a, c), reference_ssim(a, c), 1e-9) << s[0] << "x" << s[1];
    }
}

TEST(MetricsSsim, ValidRegionOnlyNoPadding) {
    // 21 x 11: window positions x0 = 0..10 on the single row y0 = 0. A change
    // at pixel (0, 5) lies only in the window at x0 = 0, so with the other 10
    // windows identical (SSIM 1) the mean is (s0 + 10) / 11 where s0 is that
    // window's SSIM; in particular it is well above the value of a padded
    // computation's many border windows. Check against the reference and that
    // exactly one window differs: mean > 10/11.
    Image a = make_image(21, 11, 90, 90, 90);
    Image b = a;
    b.at(0, 5)[0] = 250;
    const double s = proclod::ssim(a, b);
    EXPECT_NEAR(s, reference_ssim(a, b), 1e-9);
    EXPECT_LT(s, 1.0);
    EXPECT_GT(s, 10.0 / 11.0);
}

TEST(MetricsSsim, SmallerThanWindowUsesOneGlobalWindow) {
    // 3 x 1 grey images: Y = v (R = G = B = v, weights sum to 1).
    // a = 0, 30, 60: mu_a = 30, var_a = (900 + 0 + 900) / 3 = 600
    // b = 10, 10, 40: mu_b = 20, var_b = (100 + 100 + 400) / 3 = 200
    // cov = ((-30)(-10) + 0 (-10) + (30)(20)) / 3 = 300
    Image a = make_image(3, 1, 0, 0, 0);
    Image b = make_image(3, 1, 0, 0, 0);
    const std::uint8_t av[3] = {0, 30, 60}, bv[3] = {10, 10, 40};
    for (int x = 0; x < 3; ++x)
        for (int c = 0; c < 3; ++c) {
            a.at(x, 0)[c] = av[x];
            b.at(x, 0)[c] = bv[x];
        }
    const double expected = ((2 * 30.0 * 20.0 + kC1) * (2 * 300.0 + kC2)) /
                            ((900.0 + 400.0 + kC1) * (600.0 + 200.0 + kC2));
    EXPECT_NEAR(proclod::ssim(a, b), expected, 1e-9);
    EXPECT_NEAR(proclod::ssim(b, a), expected, 1e-9);
    EXPECT_NEAR(proclod::ssim(a, a), 1.0, 1e-12);

    // One dimension below 11 is enough: 10 x 40 constants use the closed form.
    const Image c = make_image(10, 40, 50, 50, 50), d = make_image(10, 40, 80, 80, 80);
    EXPECT_NEAR(proclod::ssim(c, d), (2 * 50.0 * 80.0 + kC1) / (2500.0 + 6400.0 + kC1), 1e-9);
    // 1 x 1.
    EXPECT_NEAR(proclod::ssim(make_image(1, 1, 9, 9, 9), make_image(1, 1, 9, 9, 9)), 1.0, 1e-12);
}

// --- coverage IoU -----------------------------------------------------------

void fill_rect(Image& img, int x0, int y0, int x1, int y1, std::uint8_t r, std::uint8_t g, std::uint8_t b,
               std::uint8_t a) {
    for (int y = y0; y < y1; ++y)
        for (int x = x0; x < x1; ++x) {
            std::uint8_t* p = img.at(x, y);
            p[0] = r;
            p[1] = g;
            p[2] = b;
            p[3] = a;
        }
}

TEST(MetricsCoverage, OverlappingRectanglesByAlpha) {
    // A = [5,20) x [5,15): 150 px; B = [10,30) x [8,20): 240 px;
    // A & B = [10,20) x [8,15): 70 px; union = 150 + 240 - 70 = 320.
    Image a = make_image(40, 30, 0, 0, 0, 0);
    Image b = a;
    fill_rect(a, 5, 5, 20, 15, 200, 0, 0, 255);
    fill_rect(b, 10, 8, 30, 20, 0, 0, 200, 128);
    EXPECT_NEAR(proclod::coverage_iou(a, b), 70.0 / 320.0, 1e-15);
    EXPECT_NEAR(proclod::coverage_iou(b, a, CoverageOptions::by_alpha()), 70.0 / 320.0, 1e-15);
    // With threshold 128, B (alpha 128) is not covered: IoU = 0 / 150.
    EXPECT_EQ(proclod::coverage_iou(a, b, CoverageOptions::by_alpha(128)), 0.0);
    EXPECT_EQ(proclod::coverage_iou(a, a), 1.0);
}

TEST(MetricsCoverage, OverlappingRectanglesByBackgroundColour) {
    // Opaque background (30, 60, 90); same rectangles as above.
    Image a = make_image(40, 30, 30, 60, 90);
    Image b = a;
    fill_rect(a, 5, 5, 20, 15, 200, 0, 0, 255);
    fill_rect(b, 10, 8, 30, 20, 30, 60, 200, 255);  // differs in B only
    const CoverageOptions bg = CoverageOptions::by_background(30, 60, 90);
    EXPECT_NEAR(proclod::coverage_iou(a, b, bg), 70.0 / 320.0, 1e-15);
    // Alpha mode sees everything covered in both: IoU 1.
    EXPECT_EQ(proclod::coverage_iou(a, b), 1.0);

    // Tolerance: 6 pixels of a off the background by 2 in G. With tolerance 0
    // they are covered (A grows to 156, union 326); with tolerance 2 not.
    Image a2 = a;
    fill_rect(a2, 0, 25, 6, 26, 30, 62, 90, 255);
    EXPECT_NEAR(proclod::coverage_iou(a2, b, bg), 70.0 / 326.0, 1e-15);
    EXPECT_NEAR(proclod::coverage_iou(a2, b, CoverageOptions::by_background(30, 60, 90, 2)), 70.0 / 320.0, 1e-15);
}

TEST(MetricsCoverage, EmptyAndDisjointMasks) {
    const Image empty = make_image(16, 16, 0, 0, 0, 0);
    EXPECT_EQ(proclod::coverage_iou(empty, empty), 1.0);
    EXPECT_EQ(proclod::coverage_iou(Image{}, Image{}), 1.0);
    Image a = empty, b = empty;
    fill_rect(a, 0, 0, 4, 4, 1, 1, 1, 255);
    fill_rect(b, 8, 8, 12, 12, 1, 1, 1, 255);
    EXPECT_EQ(proclod::coverage_iou(a, b), 0.0);
    EXPECT_EQ(proclod::coverage_iou(a, empty), 0.0);
}

// --- mismatches, compare_images, diff_image ---------------------------------

TEST(MetricsMismatch, DifferentSizesGiveNaN) {
    const Image a = pattern(20, 10), b = pattern(10, 20), c = pattern(20, 11);
    EXPECT_FALSE(proclod::images_comparable(a, b));
    EXPECT_TRUE(std::isnan(proclod::psnr(a, b)));
    EXPECT_TRUE(std::isnan(proclod::ssim(a, b)));
    EXPECT_TRUE(std::isnan(proclod::coverage_iou(a, b)));
    EXPECT_TRUE(std::isnan(proclod::psnr(a, c)));
    EXPECT_TRUE(std::isnan(proclod::ssim(c, a)));
    const proclod::ImageDiff d = proclod::compare_images(a, c);
    EXPECT_TRUE(std::isnan(d.psnr));
    EXPECT_TRUE(std::isnan(d.ssim));
    EXPECT_TRUE(std::isnan(d.coverage_iou));
    EXPECT_TRUE(std::isnan(d.mean_abs_diff));
    const Image diff = proclod::diff_image(a, c);
    EXPECT_TRUE(diff.empty());
    EXPECT_TRUE(diff.rgba.empty());
}

TEST(MetricsMismatch, MalformedBufferAndEmptyImages) {
    Image a = pattern(8, 8);
    Image bad = a;
    bad.rgba.pop_back();
    EXPECT_FALSE(proclod::images_comparable(a, bad));
    EXPECT_TRUE(std::isnan(proclod::psnr(a, bad)));
    EXPECT_TRUE(std::isnan(proclod::ssim(a, bad)));
    EXPECT_TRUE(std::isnan(proclod::coverage_iou(a, bad)));
    // 0 x 0: comparable, but no pixels for PSNR / SSIM / mean difference.
    EXPECT_TRUE(proclod::images_comparable(Image{}, Image{}));
    EXPECT_TRUE(std::isnan(proclod::psnr(Image{}, Image{})));
    EXPECT_TRUE(std::isnan(proclod::ssim(Image{}, Image{})));
    const proclod::ImageDiff d = proclod::compare_images(Image{}, Image{});
    EXPECT_EQ(d.coverage_iou, 1.0);
    EXPECT_TRUE(std::isnan(d.mean_abs_diff));
}

TEST(MetricsDiff, CompareImagesAgreesWithParts) {
    Image a = make_image(20, 20, 0, 0, 0, 0);
    fill_rect(a, 2, 2, 12, 12, 100, 150, 200, 255);
    Image b = make_image(20, 20, 0, 0, 0, 0);
    fill_rect(b, 2, 2, 12, 7, 100, 150, 200, 255);  // half of a's square
    const proclod::ImageDiff d = proclod::compare_images(a, b);
    EXPECT_EQ(d.psnr, proclod::psnr(a, b));
    EXPECT_EQ(d.ssim, proclod::ssim(a, b));
    EXPECT_NEAR(d.coverage_iou, 50.0 / 100.0, 1e-15);
    // 50 pixels differ by (100, 150, 200): sum 450 each, over 3 * 400 values.
    EXPECT_NEAR(d.mean_abs_diff, 50.0 * 450.0 / 1200.0, 1e-12);
    // MSE = 50 (100^2 + 150^2 + 200^2) / 1200.
    EXPECT_NEAR(d.psnr, 10.0 * std::log10(65025.0 / (50.0 * 72500.0 / 1200.0)), 1e-9);
}

TEST(MetricsDiff, DiffImageAmplifiesByFourAndClamps) {
    Image a = make_image(2, 1, 10, 200, 50, 0);
    Image b = make_image(2, 1, 13, 100, 50, 255);
    b.at(1, 0)[0] = 0;  // |10 - 0| * 4 = 40
    const Image d = proclod::diff_image(a, b);
    ASSERT_EQ(d.width, 2);
    ASSERT_EQ(d.height, 1);
    ASSERT_EQ(d.rgba.size(), 8u);
    EXPECT_EQ(d.at(0, 0)[0], 12);   // |10 - 13| * 4
    EXPECT_EQ(d.at(0, 0)[1], 255);  // |200 - 100| * 4 = 400, clamped
    EXPECT_EQ(d.at(0, 0)[2], 0);
    EXPECT_EQ(d.at(0, 0)[3], 255);
    EXPECT_EQ(d.at(1, 0)[0], 40);
    EXPECT_EQ(d.at(1, 0)[3], 255);
    const Image same = proclod::diff_image(a, a);
    EXPECT_EQ(same.at(1, 0)[0], 0);
    EXPECT_EQ(same.at(1, 0)[3], 255);
}

}  // namespace
