// ORB extraction: the number of features asked for, spread over the whole image (not clustered
// where the texture is strongest), and descriptors that survive an in-plane rotation.
#include <cmath>
#include <random>

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include "core/feature/orb_extractor.hpp"

namespace blindnav {
namespace {

const camera::PinholeCamera kCamera(525, 525, 319.5, 239.5, 640, 480);

// Random shapes everywhere, with much stronger contrast in the left third (the case that makes
// OpenCV's plain ORB put nearly all its features there).
cv::Mat textured_image(unsigned seed) {
    std::mt19937 rng(seed);
    std::uniform_int_distribution<int> x(0, 639), y(0, 479), r(2, 9), g(0, 255);
    cv::Mat img(480, 640, CV_8U, cv::Scalar(128));
    for (int i = 0; i < 2500; ++i) {
        const cv::Point c(x(rng), y(rng));
        const int contrast = c.x < 213 ? 255 : 60;
        const int value = 128 + (g(rng) - 128) * contrast / 255;
        if (i % 2 == 0) {
            cv::circle(img, c, r(rng), cv::Scalar(value), cv::FILLED, cv::LINE_AA);
        } else {
            cv::rectangle(img, c, c + cv::Point(r(rng), r(rng)), cv::Scalar(value), cv::FILLED, cv::LINE_AA);
        }
    }
    return img;
}

TEST(Hamming, CountsTheDifferingBitsOnEveryBuild) {
    // Descriptor matching's hot loop (std::popcount: POPCNT on x86-64-v2, NEON's CNT on aarch64)
    // against a bit-by-bit count; run on both builds (make test, make cross-test).
    auto by_bits = [](const feature::Descriptor& a, const feature::Descriptor& b) {
        int n = 0;
        for (std::size_t w = 0; w < a.size(); ++w) {
            for (int bit = 0; bit < 64; ++bit)
                n += static_cast<int>(((a[w] ^ b[w]) >> bit) & 1u);
        }
        return n;
    };
    const feature::Descriptor zero{}, ones{~0ull, ~0ull, ~0ull, ~0ull};
    EXPECT_EQ(feature::hamming(zero, zero), 0);
    EXPECT_EQ(feature::hamming(zero, ones), 256);
    for (std::size_t w = 0; w < 4; ++w) {
        for (int bit = 0; bit < 64; ++bit) {
            feature::Descriptor one{};
            one[w] = 1ull << bit;
            EXPECT_EQ(feature::hamming(zero, one), 1);
            EXPECT_EQ(feature::hamming(ones, one), 255);
        }
    }
    std::mt19937_64 rng(3);
    for (int i = 0; i < 10000; ++i) {
        const feature::Descriptor a{rng(), rng(), rng(), rng()}, b{rng(), rng(), rng(), rng()};
        ASSERT_EQ(feature::hamming(a, b), by_bits(a, b));
        ASSERT_EQ(feature::hamming(a, b), feature::hamming(b, a));
    }
}

TEST(OrbExtractor, GivesTheAskedNumberSpreadOverTheImage) {
    feature::OrbExtractor extractor(camera::OrbSettings{}, kCamera);
    feature::Features f;
    extractor.extract(textured_image(1), f);
    EXPECT_GE(f.size(), 1800u);
    EXPECT_LE(f.size(), 2100u);
    EXPECT_EQ(f.descriptors.size(), f.size());
    EXPECT_EQ(f.undistorted.size(), f.size());
    // An 8x6 grid: a uniform spread puts 2.1 % in each cell; the emptiest holds 0.9 % on x86-64 and
    // 0.75 % in the aarch64 build (rounding differs somewhere between the two builds' OpenCV,
    // libm and Eigen; not traced).
    std::vector<int> cells(48, 0);
    std::vector<int> per_level(8, 0);
    for (const auto& k : f.keypoints) {
        ASSERT_GE(k.octave, 0);
        ASSERT_LT(k.octave, 8);
        ++per_level[static_cast<std::size_t>(k.octave)];
        ++cells[static_cast<std::size_t>(std::min(5, static_cast<int>(k.pt.y / 80)) * 8 +
                                         std::min(7, static_cast<int>(k.pt.x / 80)))];
    }
    const auto n = static_cast<double>(f.size());
    for (int c : cells) {
        EXPECT_GT(c / n, 0.006) << c << " of " << n;
        EXPECT_LT(c / n, 0.05);
    }
    // Features on every level, fewer on the smaller ones.
    for (int l : per_level)
        EXPECT_GT(l, 0);
    EXPECT_GT(per_level[0], per_level[7]);
}

// A smooth bright blob centred at a sub-pixel place: its centroid on every pyramid level, taken
// back to the full image, must land where the blob is. ORB-SLAM's x * 1.2^level misses by about a
// pixel on the top levels (the rounded level sizes, and resize's pixel-centre convention).
TEST(OrbExtractor, LevelPointsMapBackToTheirPlaceInTheFullImage) {
    const double sigma = 12;
    for (const cv::Point2d centre :
         {cv::Point2d(100.3, 90.7), cv::Point2d(540.6, 390.2), cv::Point2d(320.1, 240.4)}) {
        cv::Mat img(480, 640, CV_8U);
        for (int y = 0; y < img.rows; ++y)
            for (int x = 0; x < img.cols; ++x) {
                const double r2 = (x - centre.x) * (x - centre.x) + (y - centre.y) * (y - centre.y);
                img.at<std::uint8_t>(y, x) =
                    cv::saturate_cast<std::uint8_t>(20 + 220 * std::exp(-r2 / (2 * sigma * sigma)));
            }
        feature::OrbExtractor extractor(camera::OrbSettings{}, kCamera);
        feature::Features f;
        extractor.extract(img, f);
        for (int l = 0; l < extractor.levels(); ++l) {
            const cv::Mat& level = extractor.level_image(l);
            ASSERT_FALSE(level.empty()) << "level " << l;
            // Centroid of the blob above the background, within 3 sigma of where it should be.
            const double scale = static_cast<double>(img.cols) / level.cols;
            const double reach = 3 * sigma / scale;
            const cv::Point2d guess(centre.x / scale, centre.y / scale);
            double sw = 0, sx = 0, sy = 0;
            for (int y = std::max(0, static_cast<int>(guess.y - reach));
                 y <= std::min(level.rows - 1, static_cast<int>(guess.y + reach)); ++y)
                for (int x = std::max(0, static_cast<int>(guess.x - reach));
                     x <= std::min(level.cols - 1, static_cast<int>(guess.x + reach)); ++x) {
                    const double w = std::max(0.0, level.at<std::uint8_t>(y, x) - 20.0);
                    sw += w;
                    sx += w * x;
                    sy += w * y;
                }
            ASSERT_GT(sw, 0);
            const cv::Point2f back = extractor.to_full_image(
                cv::Point2f(static_cast<float>(sx / sw), static_cast<float>(sy / sw)), l);
            EXPECT_NEAR(back.x, centre.x, 0.1) << "level " << l << " blob at " << centre;
            EXPECT_NEAR(back.y, centre.y, 0.1) << "level " << l << " blob at " << centre;
        }
    }
}

struct RotationCase {
    double angle_deg;
    double min_repeatable;  // share of features found again at the same place and level
};
class OrbRotation : public ::testing::TestWithParam<RotationCase> {};

// A head rolls a few degrees while walking; 30 degrees is a hard case. Measured here: about half of
// the features repeat at the same place and level (the even spread keeps weak corners, whose ranking
// changes under rotation: a known gap to OpenCV's Harris-ranked ORB), and of those about 90 % find
// their counterpart by descriptor alone among all 2000 features of the other image.
INSTANTIATE_TEST_SUITE_P(Angles, OrbRotation,
                         ::testing::Values(RotationCase{5, 0.45}, RotationCase{15, 0.45},
                                           RotationCase{30, 0.45}));

TEST_P(OrbRotation, DescriptorsSurviveAnInPlaneRotation) {
    const cv::Mat a = textured_image(2);
    const double angle = GetParam().angle_deg;
    const cv::Mat rot = cv::getRotationMatrix2D(cv::Point2f(319.5f, 239.5f), angle, 1.0);
    cv::Mat b;
    cv::warpAffine(a, b, rot, a.size(), cv::INTER_LINEAR, cv::BORDER_CONSTANT, cv::Scalar(128));
    feature::OrbExtractor extractor(camera::OrbSettings{}, kCamera);
    feature::Features fa, fb;
    extractor.extract(a, fa);
    extractor.extract(b, fb);
    int considered = 0, repeated = 0, matched = 0, angle_ok = 0;
    for (std::size_t i = 0; i < fa.size(); ++i) {
        const cv::Point2f p = fa.keypoints[i].pt;
        if (cv::norm(p - cv::Point2f(319.5f, 239.5f)) > 180)
            continue;  // stays inside the rotated image
        ++considered;
        const cv::Point2f q(static_cast<float>(rot.at<double>(0, 0) * p.x + rot.at<double>(0, 1) * p.y +
                                               rot.at<double>(0, 2)),
                            static_cast<float>(rot.at<double>(1, 0) * p.x + rot.at<double>(1, 1) * p.y +
                                               rot.at<double>(1, 2)));
        const int level = fa.keypoints[i].octave;
        const double tolerance = 2.0 * std::pow(1.2, level);
        int truth = -1;
        for (std::size_t j = 0; j < fb.size(); ++j) {
            if (fb.keypoints[j].octave == level && cv::norm(fb.keypoints[j].pt - q) < tolerance)
                truth = static_cast<int>(j);
        }
        if (truth < 0)
            continue;
        ++repeated;
        int best = -1, best_d = 256;
        for (std::size_t j = 0; j < fb.size(); ++j) {
            const int d = feature::hamming(fa.descriptors[i], fb.descriptors[j]);
            if (d < best_d) {
                best_d = d;
                best = static_cast<int>(j);
            }
        }
        const cv::KeyPoint& k = fb.keypoints[static_cast<std::size_t>(best)];
        if (cv::norm(k.pt - q) < 1.5 * tolerance)
            ++matched;
        // OpenCV's rotation is counter-clockwise on screen; keypoint angles grow clockwise (y down).
        double da = std::fmod(
            fa.keypoints[i].angle - fb.keypoints[static_cast<std::size_t>(truth)].angle - angle + 720.0,
            360.0);
        if (da > 180)
            da -= 360;
        if (std::abs(da) < 10)
            ++angle_ok;
    }
    ASSERT_GT(considered, 500);
    EXPECT_GT(static_cast<double>(repeated) / considered, GetParam().min_repeatable);
    EXPECT_GT(static_cast<double>(matched) / repeated, 0.85);
    EXPECT_GT(static_cast<double>(angle_ok) / repeated, 0.75);
}

}  // namespace
}  // namespace blindnav
