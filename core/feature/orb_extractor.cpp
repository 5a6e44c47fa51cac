#include "core/feature/orb_extractor.hpp"

#include <algorithm>
#include <array>
#include <cmath>

#include <opencv2/features2d.hpp>
#include <opencv2/imgproc.hpp>

#include "core/feature/brief_pattern.hpp"
#include "core/feature/pyramid_coordinates.hpp"

namespace blindnav::feature {
namespace {

constexpr int kBorder = 16;        // keypoints keep this far from the level's edge
constexpr int kOrientRadius = 15;  // intensity-centroid disk
constexpr int kCell = 32;          // FAST detection cell (pixels of the level)

float orientation(const cv::Mat& img, cv::Point2f pt, const std::vector<int>& extent) {
    // Intensity centroid over the disk, rows taken in symmetric pairs and integer sums (as ORB does):
    // half the passes, and loops the compiler vectorizes.
    const std::uint8_t* centre = img.ptr<std::uint8_t>(cvRound(pt.y)) + cvRound(pt.x);
    const auto step = static_cast<std::ptrdiff_t>(img.step[0]);
    int m10 = 0, m01 = 0;
    for (int dx = -kOrientRadius; dx <= kOrientRadius; ++dx)
        m10 += dx * centre[dx];
    for (int dy = 1; dy <= kOrientRadius; ++dy) {
        const int e = extent[static_cast<std::size_t>(dy)];
        const std::uint8_t* below = centre + dy * step;
        const std::uint8_t* above = centre - dy * step;
        int row_difference = 0;
        for (int dx = -e; dx <= e; ++dx) {
            const int b = below[dx], a = above[dx];
            row_difference += b - a;
            m10 += dx * (b + a);
        }
        m01 += dy * row_difference;
    }
    float angle =
        static_cast<float>(std::atan2(static_cast<double>(m01), static_cast<double>(m10)) * 180.0 / CV_PI);
    return angle < 0 ? angle + 360.f : angle;
}

// The BRIEF pattern rotated to 64 orientations (5.6 degree steps, finer than the 12 degree steps
// of the original steered BRIEF), as signed byte offsets: 64 KB, so the table stays in cache.
constexpr int kAngleBins = 64;
struct RotatedTest {
    std::int8_t x1, y1, x2, y2;
};
using RotatedPattern = std::array<std::array<RotatedTest, kBriefPairs>, kAngleBins>;

const RotatedPattern& rotated_pattern() {
    static const RotatedPattern table = [] {
        RotatedPattern t;
        const auto& pattern = brief_pattern();
        for (int b = 0; b < kAngleBins; ++b) {
            const double a = 2 * CV_PI * b / kAngleBins, c = std::cos(a), s = std::sin(a);
            for (int i = 0; i < kBriefPairs; ++i) {
                const BriefPair& p = pattern[static_cast<std::size_t>(i)];
                auto rx = [&](int x, int y) { return static_cast<std::int8_t>(cvRound(c * x - s * y)); };
                auto ry = [&](int x, int y) { return static_cast<std::int8_t>(cvRound(s * x + c * y)); };
                t[static_cast<std::size_t>(b)][static_cast<std::size_t>(i)] = {
                    rx(p.x1, p.y1), ry(p.x1, p.y1), rx(p.x2, p.y2), ry(p.x2, p.y2)};
            }
        }
        return t;
    }();
    return table;
}

Descriptor describe(const cv::Mat& blurred, cv::Point2f pt, float angle_deg) {
    const int bin = static_cast<int>(std::lround(angle_deg * kAngleBins / 360.0)) % kAngleBins;
    const auto& tests = rotated_pattern()[static_cast<std::size_t>(bin)];
    const std::uint8_t* centre = blurred.ptr<std::uint8_t>(cvRound(pt.y)) + cvRound(pt.x);
    const auto step = static_cast<std::ptrdiff_t>(blurred.step[0]);
    Descriptor d{};
    for (std::size_t w = 0; w < 4; ++w) {
        std::uint64_t bits = 0;
        for (std::size_t i = 0; i < 64; ++i) {
            const RotatedTest& t = tests[w * 64 + i];
            const bool less = centre[t.y1 * step + t.x1] < centre[t.y2 * step + t.x2];
            bits |= static_cast<std::uint64_t>(less) << i;
        }
        d[w] = bits;
    }
    return d;
}

// Keeps `wanted` keypoints spread over the level: a grid of about `wanted` cells, each cell's
// corners ranked by response; every cell gives its best before any gives its second.
void keep_spread(std::vector<cv::KeyPoint>& kps, int wanted, cv::Size size) {
    if (static_cast<int>(kps.size()) <= wanted)
        return;
    const double cell = std::max(8.0, std::sqrt(static_cast<double>(size.area()) / wanted));
    const int cols = std::max(1, static_cast<int>(std::ceil(size.width / cell)));
    const int rows = std::max(1, static_cast<int>(std::ceil(size.height / cell)));
    // Rank of each corner within its cell (0 = strongest), then the best `wanted` by (rank, response):
    // flat sorts instead of a vector per cell.
    struct Ranked {
        int cell, rank;
        float response;
        std::size_t index;
    };
    std::vector<Ranked> r(kps.size());
    for (std::size_t i = 0; i < kps.size(); ++i) {
        const int cx = std::min(cols - 1, static_cast<int>(kps[i].pt.x / cell));
        const int cy = std::min(rows - 1, static_cast<int>(kps[i].pt.y / cell));
        r[i] = {cy * cols + cx, 0, kps[i].response, i};
    }
    std::sort(r.begin(), r.end(), [](const Ranked& a, const Ranked& b) {
        return a.cell < b.cell || (a.cell == b.cell && (a.response > b.response ||
                                                        (a.response == b.response && a.index < b.index)));
    });
    for (std::size_t i = 1; i < r.size(); ++i) {
        if (r[i].cell == r[i - 1].cell)
            r[i].rank = r[i - 1].rank + 1;
    }
    auto better = [](const Ranked& a, const Ranked& b) {
        return a.rank < b.rank || (a.rank == b.rank && (a.response > b.response ||
                                                        (a.response == b.response && a.index < b.index)));
    };
    std::nth_element(r.begin(), r.begin() + wanted, r.end(), better);
    std::sort(r.begin(), r.begin() + wanted, better);
    std::vector<cv::KeyPoint> out;
    out.reserve(static_cast<std::size_t>(wanted));
    for (int i = 0; i < wanted; ++i)
        out.push_back(kps[r[static_cast<std::size_t>(i)].index]);
    kps.swap(out);
}

}  // namespace

OrbExtractor::OrbExtractor(const camera::OrbSettings& settings, const camera::PinholeCamera& camera)
    : settings_(settings), camera_(camera) {
    const int n = settings.n_levels;
    scales_.resize(static_cast<std::size_t>(n));
    sigma2_.resize(static_cast<std::size_t>(n));
    for (int l = 0; l < n; ++l) {
        scales_[static_cast<std::size_t>(l)] = std::pow(settings.scale_factor, l);
        sigma2_[static_cast<std::size_t>(l)] =
            scales_[static_cast<std::size_t>(l)] * scales_[static_cast<std::size_t>(l)];
    }
    // Features per level in proportion to the level's area (ORB-SLAM's geometric series).
    const double f = 1.0 / settings.scale_factor;
    double share = settings.n_features * (1 - f) / (1 - std::pow(f, n));
    int total = 0;
    per_level_.resize(static_cast<std::size_t>(n));
    for (int l = 0; l < n - 1; ++l) {
        per_level_[static_cast<std::size_t>(l)] = static_cast<int>(std::lround(share));
        total += per_level_[static_cast<std::size_t>(l)];
        share *= f;
    }
    per_level_[static_cast<std::size_t>(n - 1)] = std::max(0, settings.n_features - total);
    disk_extent_.resize(kOrientRadius + 1);
    for (int dy = 0; dy <= kOrientRadius; ++dy) {
        disk_extent_[static_cast<std::size_t>(dy)] = static_cast<int>(
            std::floor(std::sqrt(static_cast<double>(kOrientRadius * kOrientRadius - dy * dy))));
    }
    pyramid_.resize(static_cast<std::size_t>(n));
    blurred_.resize(static_cast<std::size_t>(n));
}

void OrbExtractor::detect_level(int level, std::vector<cv::KeyPoint>& kps) const {
    const cv::Mat& img = pyramid_[static_cast<std::size_t>(level)];
    kps.clear();
    const int x_end = img.cols - kBorder, y_end = img.rows - kBorder;
    const cv::Rect inner(kBorder - 3, kBorder - 3, x_end - kBorder + 6, y_end - kBorder + 6);
    if (inner.width < 8 || inner.height < 8)
        return;
    // ORB-SLAM's rule: per cell, the corners of the high threshold, or where a cell has none, those
    // of the low one. One FAST pass over the whole level at the high threshold (a call per cell cost
    // more than the detection itself), then the low threshold only in the cells left empty.
    std::vector<cv::KeyPoint>& found = fast_buffer_;
    found.clear();
    cv::FAST(img(inner), found, settings_.ini_th_fast, true);
    const int cols = (x_end - kBorder + kCell - 1) / kCell, rows = (y_end - kBorder + kCell - 1) / kCell;
    std::vector<std::uint8_t>& has = cell_strong_;
    has.assign(static_cast<std::size_t>(cols * rows), 0);
    for (auto& k : found) {
        k.pt.x += static_cast<float>(inner.x);
        k.pt.y += static_cast<float>(inner.y);
        if (k.pt.x < kBorder || k.pt.y < kBorder || k.pt.x >= x_end || k.pt.y >= y_end)
            continue;
        has[static_cast<std::size_t>(static_cast<int>((k.pt.y - kBorder) / kCell) * cols +
                                     static_cast<int>((k.pt.x - kBorder) / kCell))] = 1;
        kps.push_back(k);
    }
    for (int cy = 0; cy < rows; ++cy) {
        for (int cx = 0; cx < cols; ++cx) {
            if (has[static_cast<std::size_t>(cy * cols + cx)])
                continue;
            const int x0 = kBorder + cx * kCell, y0 = kBorder + cy * kCell;
            const int x1 = std::min(x0 + kCell, x_end), y1 = std::min(y0 + kCell, y_end);
            if (x1 - x0 < 8 || y1 - y0 < 8)
                continue;
            // FAST needs 3 pixels around a corner: detect on the cell grown by 3, keep what lies inside.
            const cv::Rect roi(x0 - 3, y0 - 3, x1 - x0 + 6, y1 - y0 + 6);
            found.clear();
            cv::FAST(img(roi), found, settings_.min_th_fast, true);
            for (auto& k : found) {
                k.pt.x += static_cast<float>(roi.x);
                k.pt.y += static_cast<float>(roi.y);
                if (k.pt.x >= x0 && k.pt.x < x1 && k.pt.y >= y0 && k.pt.y < y1)
                    kps.push_back(k);
            }
        }
    }
    keep_spread(kps, per_level_[static_cast<std::size_t>(level)], img.size());
}

cv::Point2f OrbExtractor::to_full_image(cv::Point2f p, int level) const {
    const cv::Mat& full = pyramid_[0];
    const cv::Mat& img = pyramid_.at(static_cast<std::size_t>(level));
    if (level == 0 || img.empty())
        return p;
    const Eigen::Vector2d q = level_to_full({p.x, p.y}, full.size(), img.size());
    return {static_cast<float>(q.x()), static_cast<float>(q.y())};
}

void OrbExtractor::extract(const cv::Mat& grey, Features& out) {
    CV_Assert(grey.type() == CV_8UC1);
    out.keypoints.clear();
    out.undistorted.clear();
    out.descriptors.clear();
    pyramid_[0] = grey;
    for (int l = 1; l < settings_.n_levels; ++l) {
        const double s = scales_[static_cast<std::size_t>(l)];
        const cv::Size size(static_cast<int>(std::lround(grey.cols / s)),
                            static_cast<int>(std::lround(grey.rows / s)));
        if (size.width <= 2 * kBorder + 8 || size.height <= 2 * kBorder + 8) {
            pyramid_[static_cast<std::size_t>(l)].release();
            continue;
        }
        cv::resize(pyramid_[static_cast<std::size_t>(l - 1)].empty()
                       ? grey
                       : pyramid_[static_cast<std::size_t>(l - 1)],
                   pyramid_[static_cast<std::size_t>(l)], size, 0, 0, cv::INTER_LINEAR);
    }
    std::vector<cv::KeyPoint> kps;
    for (int l = 0; l < settings_.n_levels; ++l) {
        const cv::Mat& img = pyramid_[static_cast<std::size_t>(l)];
        if (img.empty())
            continue;
        cv::GaussianBlur(img, blurred_[static_cast<std::size_t>(l)], cv::Size(7, 7), 2, 2,
                         cv::BORDER_REFLECT_101);
        detect_level(l, kps);
        const float scale = static_cast<float>(scales_[static_cast<std::size_t>(l)]);
        for (cv::KeyPoint& k : kps) {
            k.angle = orientation(img, k.pt, disk_extent_);
            k.octave = l;
            const Descriptor d = describe(blurred_[static_cast<std::size_t>(l)], k.pt, k.angle);
            k.pt = to_full_image(k.pt, l);
            k.size = 31.f * scale;
            out.keypoints.push_back(k);
            out.descriptors.push_back(d);
            out.undistorted.push_back(camera_.undistorted_pixel({k.pt.x, k.pt.y}));
        }
    }
}

}  // namespace blindnav::feature
