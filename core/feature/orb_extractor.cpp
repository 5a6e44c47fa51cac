#include "core/feature/orb_extractor.hpp"

#include <algorithm>
#include <array>
#include <cmath>

#include <opencv2/features2d.hpp>
#include <opencv2/imgproc.hpp>

#include "core/feature/brief_pattern.hpp"

namespace blindnav::feature {
namespace {

constexpr int kBorder = 16;         // keypoints keep this far from the level's edge
constexpr int kOrientRadius = 15;   // intensity-centroid disk
constexpr int kCell = 32;           // FAST detection cell (pixels of the level)

float orientation(const cv::Mat& img, cv::Point2f pt, const std::vector<int>& extent) {
    const int cx = cvRound(pt.x), cy = cvRound(pt.y);
    double m01 = 0, m10 = 0;
    for (int dy = -kOrientRadius; dy <= kOrientRadius; ++dy) {
        const std::uint8_t* row = img.ptr<std::uint8_t>(cy + dy);
        const int e = extent[static_cast<std::size_t>(std::abs(dy))];
        for (int dx = -e; dx <= e; ++dx) {
            const int v = row[cx + dx];
            m10 += dx * v;
            m01 += dy * v;
        }
    }
    float a = static_cast<float>(std::atan2(m01, m10) * 180.0 / CV_PI);
    return a < 0 ? a + 360.f : a;
}

// The BRIEF pattern rotated to 64 orientations (5.6 degree steps, finer than the 12 degree steps
// of the original steered BRIEF), as offsets in pixels.
constexpr int kAngleBins = 64;
struct RotatedPattern {
    std::array<std::array<cv::Point, 2 * kBriefPairs>, kAngleBins> points;
};

const RotatedPattern& rotated_pattern() {
    static const RotatedPattern table = [] {
        RotatedPattern t;
        const auto& pattern = brief_pattern();
        for (int b = 0; b < kAngleBins; ++b) {
            const double a = 2 * CV_PI * b / kAngleBins, c = std::cos(a), s = std::sin(a);
            for (int i = 0; i < kBriefPairs; ++i) {
                const BriefPair& p = pattern[static_cast<std::size_t>(i)];
                auto rot = [&](int x, int y) { return cv::Point(cvRound(c * x - s * y), cvRound(s * x + c * y)); };
                t.points[static_cast<std::size_t>(b)][static_cast<std::size_t>(2 * i)] = rot(p.x1, p.y1);
                t.points[static_cast<std::size_t>(b)][static_cast<std::size_t>(2 * i + 1)] = rot(p.x2, p.y2);
            }
        }
        return t;
    }();
    return table;
}

Descriptor describe(const cv::Mat& blurred, cv::Point2f pt, float angle_deg) {
    const int bin = static_cast<int>(std::lround(angle_deg * kAngleBins / 360.0)) % kAngleBins;
    const auto& pts = rotated_pattern().points[static_cast<std::size_t>(bin)];
    const std::uint8_t* centre = blurred.ptr<std::uint8_t>(cvRound(pt.y)) + cvRound(pt.x);
    const auto step = static_cast<std::ptrdiff_t>(blurred.step[0]);
    Descriptor d{};
    for (int i = 0; i < kBriefPairs; ++i) {
        const cv::Point& a = pts[static_cast<std::size_t>(2 * i)];
        const cv::Point& b = pts[static_cast<std::size_t>(2 * i + 1)];
        if (centre[a.y * step + a.x] < centre[b.y * step + b.x]) d[static_cast<std::size_t>(i / 64)] |= 1ULL << (i % 64);
    }
    return d;
}

// Keeps `wanted` keypoints spread over the level: a grid of about `wanted` cells, each cell's
// corners ranked by response; every cell gives its best before any gives its second.
void keep_spread(std::vector<cv::KeyPoint>& kps, int wanted, cv::Size size) {
    if (static_cast<int>(kps.size()) <= wanted) return;
    const double cell = std::max(8.0, std::sqrt(static_cast<double>(size.area()) / wanted));
    const int cols = std::max(1, static_cast<int>(std::ceil(size.width / cell)));
    const int rows = std::max(1, static_cast<int>(std::ceil(size.height / cell)));
    std::vector<std::vector<cv::KeyPoint>> cells(static_cast<std::size_t>(cols * rows));
    for (const auto& k : kps) {
        const int cx = std::min(cols - 1, static_cast<int>(k.pt.x / cell));
        const int cy = std::min(rows - 1, static_cast<int>(k.pt.y / cell));
        cells[static_cast<std::size_t>(cy * cols + cx)].push_back(k);
    }
    for (auto& c : cells) {
        std::sort(c.begin(), c.end(), [](const cv::KeyPoint& a, const cv::KeyPoint& b) { return a.response > b.response; });
    }
    std::vector<cv::KeyPoint> out;
    out.reserve(static_cast<std::size_t>(wanted));
    for (std::size_t rank = 0; static_cast<int>(out.size()) < wanted; ++rank) {
        std::vector<cv::KeyPoint> layer;
        for (const auto& c : cells) {
            if (rank < c.size()) layer.push_back(c[rank]);
        }
        if (layer.empty()) break;
        // Within a rank, stronger corners first (the last rank may be cut).
        std::sort(layer.begin(), layer.end(), [](const cv::KeyPoint& a, const cv::KeyPoint& b) { return a.response > b.response; });
        for (const auto& k : layer) {
            if (static_cast<int>(out.size()) >= wanted) break;
            out.push_back(k);
        }
    }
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
        sigma2_[static_cast<std::size_t>(l)] = scales_[static_cast<std::size_t>(l)] * scales_[static_cast<std::size_t>(l)];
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
        disk_extent_[static_cast<std::size_t>(dy)] =
            static_cast<int>(std::floor(std::sqrt(static_cast<double>(kOrientRadius * kOrientRadius - dy * dy))));
    }
    pyramid_.resize(static_cast<std::size_t>(n));
    blurred_.resize(static_cast<std::size_t>(n));
}

void OrbExtractor::detect_level(int level, std::vector<cv::KeyPoint>& kps) const {
    const cv::Mat& img = pyramid_[static_cast<std::size_t>(level)];
    kps.clear();
    const int x_end = img.cols - kBorder, y_end = img.rows - kBorder;
    std::vector<cv::KeyPoint> found;
    // FAST needs 3 pixels around a corner: detect on a cell grown by 3, keep what lies inside.
    for (int y0 = kBorder; y0 < y_end; y0 += kCell) {
        for (int x0 = kBorder; x0 < x_end; x0 += kCell) {
            const int x1 = std::min(x0 + kCell, x_end), y1 = std::min(y0 + kCell, y_end);
            if (x1 - x0 < 8 || y1 - y0 < 8) continue;
            const cv::Rect roi(x0 - 3, y0 - 3, x1 - x0 + 6, y1 - y0 + 6);
            found.clear();
            cv::FAST(img(roi), found, settings_.ini_th_fast, true);
            if (found.empty()) cv::FAST(img(roi), found, settings_.min_th_fast, true);
            for (auto& k : found) {
                k.pt.x += static_cast<float>(roi.x);
                k.pt.y += static_cast<float>(roi.y);
                if (k.pt.x >= x0 && k.pt.x < x1 && k.pt.y >= y0 && k.pt.y < y1) kps.push_back(k);
            }
        }
    }
    keep_spread(kps, per_level_[static_cast<std::size_t>(level)], img.size());
}

void OrbExtractor::extract(const cv::Mat& grey, Features& out) {
    CV_Assert(grey.type() == CV_8UC1);
    out.keypoints.clear();
    out.undistorted.clear();
    out.descriptors.clear();
    pyramid_[0] = grey;
    for (int l = 1; l < settings_.n_levels; ++l) {
        const double s = scales_[static_cast<std::size_t>(l)];
        const cv::Size size(static_cast<int>(std::lround(grey.cols / s)), static_cast<int>(std::lround(grey.rows / s)));
        if (size.width <= 2 * kBorder + 8 || size.height <= 2 * kBorder + 8) {
            pyramid_[static_cast<std::size_t>(l)].release();
            continue;
        }
        cv::resize(pyramid_[static_cast<std::size_t>(l - 1)].empty() ? grey : pyramid_[static_cast<std::size_t>(l - 1)],
                   pyramid_[static_cast<std::size_t>(l)], size, 0, 0, cv::INTER_LINEAR);
    }
    std::vector<cv::KeyPoint> kps;
    for (int l = 0; l < settings_.n_levels; ++l) {
        const cv::Mat& img = pyramid_[static_cast<std::size_t>(l)];
        if (img.empty()) continue;
        cv::GaussianBlur(img, blurred_[static_cast<std::size_t>(l)], cv::Size(7, 7), 2, 2, cv::BORDER_REFLECT_101);
        detect_level(l, kps);
        const float scale = static_cast<float>(scales_[static_cast<std::size_t>(l)]);
        for (cv::KeyPoint& k : kps) {
            k.angle = orientation(img, k.pt, disk_extent_);
            k.octave = l;
            const Descriptor d = describe(blurred_[static_cast<std::size_t>(l)], k.pt, k.angle);
            k.pt *= scale;  // to level-0 coordinates
            k.size = 31.f * scale;
            out.keypoints.push_back(k);
            out.descriptors.push_back(d);
            out.undistorted.push_back(camera_.undistorted_pixel({k.pt.x, k.pt.y}));
        }
    }
}

}  // namespace blindnav::feature
