// Patch alignment against known motions: a sub-pixel shift with an exposure change, and a rotation
// with a change of scale, must be recovered; another texture must not be "aligned".
#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include "core/match/patch_alignment.hpp"

namespace blindnav {
namespace {

// Smooth random texture: blurred noise, contrast stretched to most of the 8-bit range.
cv::Mat texture(unsigned seed, int size = 240) {
    cv::Mat noise(size, size, CV_32F);
    cv::RNG rng(seed);
    rng.fill(noise, cv::RNG::NORMAL, 0, 1);
    cv::GaussianBlur(noise, noise, cv::Size(0, 0), 2.0);
    cv::normalize(noise, noise, 20, 235, cv::NORM_MINMAX);
    cv::Mat out;
    noise.convertTo(out, CV_8U);
    return out;
}

// `current` = `reference` moved by x_cur = M x_ref + t, with brightness gain and offset.
cv::Mat moved(const cv::Mat& reference, const cv::Matx23d& m, double gain, double offset) {
    cv::Mat out;
    cv::warpAffine(reference, out, cv::Mat(m), reference.size(), cv::INTER_CUBIC, cv::BORDER_REFLECT);
    out.convertTo(out, CV_8U, gain, offset);
    return out;
}

struct Outcome {
    std::vector<double> errors;  // of the aligned ones, pixels
    int aligned = 0, mismatch = 0, not_applicable = 0;
};

Outcome align_grid(const cv::Mat& ref, const cv::Mat& cur, const cv::Matx23d& m,
                   const Eigen::Vector2d& start_offset) {
    Outcome o;
    const Eigen::Matrix2d a{{m(0, 0), m(0, 1)}, {m(1, 0), m(1, 1)}};
    for (int y = 60; y <= 180; y += 10) {
        for (int x = 60; x <= 180; x += 10) {
            const Eigen::Vector2d r(x, y);
            const Eigen::Vector2d truth = a * r + Eigen::Vector2d(m(0, 2), m(1, 2));
            Eigen::Vector2d c = truth + start_offset;
            switch (match::align_patch(ref, r, a, cur, c)) {
                case match::PatchAlignment::aligned:
                    ++o.aligned;
                    o.errors.push_back((c - truth).norm());
                    break;
                case match::PatchAlignment::mismatch:
                    ++o.mismatch;
                    break;
                case match::PatchAlignment::not_applicable:
                    ++o.not_applicable;
                    break;
            }
        }
    }
    std::sort(o.errors.begin(), o.errors.end());
    return o;
}

TEST(PatchAlignment, RecoversASubPixelShiftUnderAnExposureChange) {
    const cv::Mat ref = texture(1);
    const cv::Matx23d m(1, 0, 0.37, 0, 1, -0.61);
    const cv::Mat cur = moved(ref, m, 1.15, -8);
    // Started where a detector would be: up to a pixel and a half off.
    const Outcome o = align_grid(ref, cur, m, Eigen::Vector2d(1.0, -1.1));
    const int total = o.aligned + o.mismatch + o.not_applicable;
    EXPECT_GE(o.aligned, 0.9 * total);
    ASSERT_FALSE(o.errors.empty());
    EXPECT_LT(o.errors[o.errors.size() / 2], 0.05);
    // Bilinear sampling of an 8-bit image: a few hundredths typically, the worst of 169 under 0.2.
    EXPECT_LT(o.errors.back(), 0.2);
    std::cerr << "shift: " << o.aligned << "/" << total << " aligned, error median "
              << o.errors[o.errors.size() / 2] << " px, worst " << o.errors.back() << " px\n";
}

TEST(PatchAlignment, FollowsTheGivenWarpForARotationAndAScaleChange) {
    const cv::Mat ref = texture(2);
    // 12 degrees and 1.25x about the image centre: a head turning while walking closer.
    const double c = 1.25 * std::cos(12 * CV_PI / 180), s = 1.25 * std::sin(12 * CV_PI / 180);
    const cv::Matx23d m(c, -s, 120 - (c * 120 - s * 120), s, c, 120 - (s * 120 + c * 120));
    const cv::Mat cur = moved(ref, m, 0.9, 10);
    const Outcome o = align_grid(ref, cur, m, Eigen::Vector2d(-0.8, 0.6));
    EXPECT_GE(o.aligned, 50);
    ASSERT_FALSE(o.errors.empty());
    EXPECT_LT(o.errors[o.errors.size() / 2], 0.1);
    EXPECT_LT(o.errors.back(), 0.3);
    std::cerr << "rotation and scale: " << o.aligned << " aligned, error median "
              << o.errors[o.errors.size() / 2] << " px, worst " << o.errors.back() << " px\n";
    // Without the warp the same patches are not aligned as well: the warp is what makes it work.
    int worse = 0, compared = 0;
    for (int y = 80; y <= 160; y += 20) {
        for (int x = 80; x <= 160; x += 20) {
            const Eigen::Vector2d r(x, y);
            const Eigen::Vector2d truth(m(0, 0) * x + m(0, 1) * y + m(0, 2),
                                        m(1, 0) * x + m(1, 1) * y + m(1, 2));
            Eigen::Vector2d with = truth + Eigen::Vector2d(-0.8, 0.6), without = with;
            const Eigen::Matrix2d a{{m(0, 0), m(0, 1)}, {m(1, 0), m(1, 1)}};
            const bool ok_with = match::align_patch(ref, r, a, cur, with) == match::PatchAlignment::aligned;
            const bool ok_without = match::align_patch(ref, r, Eigen::Matrix2d::Identity(), cur, without) ==
                                    match::PatchAlignment::aligned;
            if (!ok_with)
                continue;
            ++compared;
            worse += !ok_without || (without - truth).norm() > (with - truth).norm();
        }
    }
    EXPECT_GT(compared, 10);
    EXPECT_GE(worse, 0.8 * compared);
}

TEST(PatchAlignment, AnotherTextureIsAMismatch) {
    const cv::Mat ref = texture(3), other = texture(4);
    const Outcome o = align_grid(ref, other, cv::Matx23d(1, 0, 0, 0, 1, 0), Eigen::Vector2d(0, 0));
    EXPECT_EQ(o.aligned + o.mismatch + o.not_applicable, 169);
    EXPECT_LE(o.aligned, 169 / 20);  // a chance agreement now and then, not more
    std::cerr << "another texture: " << o.aligned << " of 169 aligned\n";
}

TEST(PatchAlignment, RefusesBordersFlatPatchesAndDegenerateWarps) {
    const cv::Mat ref = texture(5);
    Eigen::Vector2d c(3, 100);
    EXPECT_EQ(match::align_patch(ref, Eigen::Vector2d(100, 100), Eigen::Matrix2d::Identity(), ref, c),
              match::PatchAlignment::not_applicable);
    EXPECT_EQ(c, Eigen::Vector2d(3, 100));  // left as it was
    const cv::Mat flat(240, 240, CV_8U, cv::Scalar(128));
    c = Eigen::Vector2d(100, 100);
    EXPECT_EQ(match::align_patch(flat, Eigen::Vector2d(100, 100), Eigen::Matrix2d::Identity(), ref, c),
              match::PatchAlignment::not_applicable);
    EXPECT_EQ(match::align_patch(ref, Eigen::Vector2d(100, 100), Eigen::Matrix2d::Identity() * 0.1, ref, c),
              match::PatchAlignment::not_applicable);
    // The same image, started a pixel off: back to the exact place.
    c = Eigen::Vector2d(101, 99.3);
    ASSERT_EQ(match::align_patch(ref, Eigen::Vector2d(100, 100), Eigen::Matrix2d::Identity(), ref, c),
              match::PatchAlignment::aligned);
    EXPECT_NEAR(c.x(), 100, 0.02);
    EXPECT_NEAR(c.y(), 100, 0.02);
}

}  // namespace
}  // namespace blindnav
