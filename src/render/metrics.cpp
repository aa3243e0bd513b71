// Image-fidelity measures (see include/proclod/image_metrics.hpp).
//
// SSIM is computed in horizontal strips of output rows. Each strip keeps a
// rolling buffer of the last 11 horizontally filtered rows of the five moment
// images (Ya, Yb, Ya^2, Yb^2, Ya*Yb); each output row is then the vertical
// 11-tap combination of that buffer. Strips are independent (each one filters
// the 10 rows of overlap itself) and run in parallel; their sums are added in
// strip order, so the result does not depend on the number of threads.
#include "proclod/image_metrics.hpp"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <vector>

namespace proclod {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr int kWin = 11;             // SSIM window side
constexpr int kRad = kWin / 2;       // 5
static_assert(kWin == 11, "the filter loops below are unrolled for 11 symmetric taps");
constexpr double kSigma = 1.5;
constexpr double kC1 = (0.01 * 255.0) * (0.01 * 255.0);
constexpr double kC2 = (0.03 * 255.0) * (0.03 * 255.0);
constexpr int kStripRows = 64;       // output rows per parallel strip

std::size_t pixel_count(const Image& img) { return std::size_t(img.width) * std::size_t(img.height); }

double luma(const std::uint8_t* p) { return 0.299 * p[0] + 0.587 * p[1] + 0.114 * p[2]; }

double ssim_formula(double mu_a, double mu_b, double var_a, double var_b, double cov) {
    return ((2.0 * mu_a * mu_b + kC1) * (2.0 * cov + kC2)) /
           ((mu_a * mu_a + mu_b * mu_b + kC1) * (var_a + var_b + kC2));
}

/// The 1D Gaussian taps, normalised to sum 1 (so the 2D window, their outer
/// product, sums to 1 as well).
std::array<double, kWin> gaussian_taps() {
    std::array<double, kWin> g{};
    double sum = 0.0;
    for (int k = 0; k < kWin; ++k) {
        const double d = double(k - kRad);
        g[k] = std::exp(-(d * d) / (2.0 * kSigma * kSigma));
        sum += g[k];
    }
    for (double& v : g) v /= sum;
    return g;
}

/// SSIM with one window covering the whole image, uniform weights.
double ssim_global(const Image& a, const Image& b) {
    const std::size_t n = pixel_count(a);
    std::vector<double> ya(n), yb(n);
    double sa = 0.0, sb = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
        ya[i] = luma(&a.rgba[i * 4]);
        yb[i] = luma(&b.rgba[i * 4]);
        sa += ya[i];
        sb += yb[i];
    }
    const double mu_a = sa / double(n), mu_b = sb / double(n);
    double vaa = 0.0, vbb = 0.0, vab = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
        const double da = ya[i] - mu_a, db = yb[i] - mu_b;
        vaa += da * da;
        vbb += db * db;
        vab += da * db;
    }
    return ssim_formula(mu_a, mu_b, vaa / double(n), vbb / double(n), vab / double(n));
}

/// Sum of the SSIM map over output rows [y0, y1) of the valid region.
double ssim_strip(const Image& a, const Image& b, const std::array<double, kWin>& g, int y0, int y1) {
    const int w = a.width;
    const int ow = w - (kWin - 1);  // valid output width
    constexpr int kMoments = 5;     // mu_a, mu_b, E[a^2], E[b^2], E[ab]

    // Input rows of this row (luma and products), full width.
    std::vector<double> in(std::size_t(kMoments) * std::size_t(w));
    // Rolling buffer: kWin rows x kMoments moments x ow, horizontally filtered.
    std::vector<double> ring(std::size_t(kWin) * kMoments * std::size_t(ow));
    std::vector<double> acc(std::size_t(kMoments) * std::size_t(ow));

    auto ring_row = [&](int slot, int m) { return ring.data() + (std::size_t(slot) * kMoments + m) * std::size_t(ow); };

    auto filter_input_row = [&](int y) {
        double* la = in.data();
        double* lb = la + w;
        double* laa = lb + w;
        double* lbb = laa + w;
        double* lab = lbb + w;
        const std::uint8_t* pa = a.at(0, y);
        const std::uint8_t* pb = b.at(0, y);
        for (int x = 0; x < w; ++x) {
            la[x] = luma(pa + 4 * x);
            lb[x] = luma(pb + 4 * x);
        }
        for (int x = 0; x < w; ++x) {
            laa[x] = la[x] * la[x];
            lbb[x] = lb[x] * lb[x];
            lab[x] = la[x] * lb[x];
        }
        const int slot = y % kWin;
        for (int m = 0; m < kMoments; ++m) {
            const double* s = in.data() + std::size_t(m) * std::size_t(w);
            double* dst = ring_row(slot, m);
            // The taps are symmetric (g[k] = g[10 - k]): 6 products per output.
            for (int x = 0; x < ow; ++x)
                dst[x] = g[5] * s[x + 5] + g[0] * (s[x] + s[x + 10]) + g[1] * (s[x + 1] + s[x + 9]) +
                         g[2] * (s[x + 2] + s[x + 8]) + g[3] * (s[x + 3] + s[x + 7]) + g[4] * (s[x + 4] + s[x + 6]);
        }
    };

    for (int y = y0; y < y0 + kWin - 1; ++y) filter_input_row(y);

    double sum = 0.0;
    for (int oy = y0; oy < y1; ++oy) {
        filter_input_row(oy + kWin - 1);
        for (int m = 0; m < kMoments; ++m) {
            double* dst = acc.data() + std::size_t(m) * std::size_t(ow);
            const double* r[kWin];
            for (int k = 0; k < kWin; ++k) r[k] = ring_row((oy + k) % kWin, m);
            for (int x = 0; x < ow; ++x)
                dst[x] = g[5] * r[5][x] + g[0] * (r[0][x] + r[10][x]) + g[1] * (r[1][x] + r[9][x]) +
                         g[2] * (r[2][x] + r[8][x]) + g[3] * (r[3][x] + r[7][x]) + g[4] * (r[4][x] + r[6][x]);
        }
        const double* mu_a = acc.data();
        const double* mu_b = mu_a + ow;
        const double* e_aa = mu_b + ow;
        const double* e_bb = e_aa + ow;
        const double* e_ab = e_bb + ow;
        double row = 0.0;
        for (int x = 0; x < ow; ++x) {
            const double ma = mu_a[x], mb = mu_b[x];
            row += ssim_formula(ma, mb, e_aa[x] - ma * ma, e_bb[x] - mb * mb, e_ab[x] - ma * mb);
        }
        sum += row;
    }
    return sum;
}

}  // namespace

bool images_comparable(const Image& a, const Image& b) {
    if (a.width != b.width || a.height != b.height || a.width < 0 || a.height < 0) return false;
    const std::size_t bytes = pixel_count(a) * 4;
    return a.rgba.size() == bytes && b.rgba.size() == bytes;
}

double psnr(const Image& a, const Image& b) {
    if (!images_comparable(a, b)) return kNaN;
    const std::size_t n = pixel_count(a);
    if (n == 0) return kNaN;
    std::uint64_t sq = 0;  // at most 3 * 255^2 * n: fits for any realistic n
    for (std::size_t i = 0; i < n; ++i) {
        const std::uint8_t* pa = &a.rgba[i * 4];
        const std::uint8_t* pb = &b.rgba[i * 4];
        for (int c = 0; c < 3; ++c) {
            const int d = int(pa[c]) - int(pb[c]);
            sq += std::uint64_t(d * d);
        }
    }
    if (sq == 0) return std::numeric_limits<double>::infinity();
    const double mse = double(sq) / (3.0 * double(n));
    return 10.0 * std::log10(255.0 * 255.0 / mse);
}

double ssim(const Image& a, const Image& b) {
    if (!images_comparable(a, b)) return kNaN;
    if (pixel_count(a) == 0) return kNaN;
    if (a.width < kWin || a.height < kWin) return ssim_global(a, b);

    const std::array<double, kWin> g = gaussian_taps();
    const int oh = a.height - (kWin - 1);
    const int ow = a.width - (kWin - 1);
    const int strips = (oh + kStripRows - 1) / kStripRows;
    std::vector<double> sums(std::size_t(strips), 0.0);
    tbb::parallel_for(0, strips, [&](int s) {
        const int y0 = s * kStripRows;
        const int y1 = std::min(oh, y0 + kStripRows);
        sums[std::size_t(s)] = ssim_strip(a, b, g, y0, y1);
    });
    double total = 0.0;
    for (double s : sums) total += s;
    return total / (double(ow) * double(oh));
}

double coverage_iou(const Image& a, const Image& b, const CoverageOptions& options) {
    if (!images_comparable(a, b)) return kNaN;
    auto covered = [&](const std::uint8_t* p) {
        if (options.mode == CoverageOptions::Mode::Alpha) return p[3] > options.alpha_threshold;
        for (int c = 0; c < 3; ++c)
            if (std::abs(int(p[c]) - int(options.background[c])) > options.tolerance) return true;
        return false;
    };
    const std::size_t n = pixel_count(a);
    std::size_t inter = 0, uni = 0;
    for (std::size_t i = 0; i < n; ++i) {
        const bool ca = covered(&a.rgba[i * 4]);
        const bool cb = covered(&b.rgba[i * 4]);
        inter += (ca && cb) ? 1 : 0;
        uni += (ca || cb) ? 1 : 0;
    }
    if (uni == 0) return 1.0;
    return double(inter) / double(uni);
}

ImageDiff compare_images(const Image& a, const Image& b, const CoverageOptions& coverage) {
    ImageDiff d;
    d.psnr = psnr(a, b);
    d.ssim = ssim(a, b);
    d.coverage_iou = coverage_iou(a, b, coverage);
    d.mean_abs_diff = kNaN;
    if (images_comparable(a, b) && pixel_count(a) > 0) {
        const std::size_t n = pixel_count(a);
        std::uint64_t s = 0;
        for (std::size_t i = 0; i < n; ++i)
            for (int c = 0; c < 3; ++c) s += std::uint64_t(std::abs(int(a.rgba[i * 4 + c]) - int(b.rgba[i * 4 + c])));
        d.mean_abs_diff = double(s) / (3.0 * double(n));
    }
    return d;
}

Image diff_image(const Image& a, const Image& b) {
    Image out;
    if (!images_comparable(a, b)) return out;
    out.width = a.width;
    out.height = a.height;
    const std::size_t n = pixel_count(a);
    out.rgba.resize(n * 4);
    for (std::size_t i = 0; i < n; ++i) {
        for (int c = 0; c < 3; ++c) {
            const int d = std::abs(int(a.rgba[i * 4 + c]) - int(b.rgba[i * 4 + c]));
            out.rgba[i * 4 + c] = std::uint8_t(std::min(255, 4 * d));
        }
        out.rgba[i * 4 + 3] = 255;
    }
    return out;
}

}  // namespace proclod
