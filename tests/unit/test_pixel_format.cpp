// Camera buffer conversion, on hand-built buffers as a V4L2 driver delivers them.
#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>

#include "core/common/error.hpp"
#include "drivers/camera/pixel_format.hpp"

namespace blindnav::drivers {
namespace {

TEST(PixelFormat, GreyHonoursTheRowStride) {
    const int w = 5, h = 3;
    const std::size_t stride = 8;  // drivers pad rows
    std::vector<std::uint8_t> buf(stride * h, 0xEE);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x)
            buf[y * stride + x] = static_cast<std::uint8_t>(10 * y + x);
    const cv::Mat g = to_grey(PixelFormat::grey, buf.data(), buf.size(), w, h, stride);
    ASSERT_EQ(g.cols, w);
    ASSERT_EQ(g.rows, h);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x)
            EXPECT_EQ(g.at<std::uint8_t>(y, x), 10 * y + x);
}

TEST(PixelFormat, YuyvGivesTheLuma) {
    const int w = 4, h = 2;
    std::vector<std::uint8_t> buf;
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; x += 2) {
            // Y0 U Y1 V, chroma bytes set to values that must not leak into the result
            buf.push_back(static_cast<std::uint8_t>(y * 50 + x));
            buf.push_back(200);
            buf.push_back(static_cast<std::uint8_t>(y * 50 + x + 1));
            buf.push_back(201);
        }
    const cv::Mat g = to_grey(PixelFormat::yuyv, buf.data(), buf.size(), w, h, 2 * w);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x)
            EXPECT_EQ(g.at<std::uint8_t>(y, x), y * 50 + x);
}

TEST(PixelFormat, MjpegDecodesToGrey) {
    cv::Mat img(48, 64, CV_8UC1);
    for (int y = 0; y < img.rows; ++y)
        for (int x = 0; x < img.cols; ++x)
            img.at<std::uint8_t>(y, x) = static_cast<std::uint8_t>(x * 3 + y);
    std::vector<std::uint8_t> jpeg;
    cv::imencode(".jpg", img, jpeg, {cv::IMWRITE_JPEG_QUALITY, 95});
    const cv::Mat g = to_grey(PixelFormat::mjpeg, jpeg.data(), jpeg.size(), 64, 48, 0);
    ASSERT_EQ(g.size(), img.size());
    EXPECT_LT(cv::norm(g, img, cv::NORM_INF), 12);  // JPEG is lossy, a little
    EXPECT_THROW(to_grey(PixelFormat::mjpeg, jpeg.data(), jpeg.size(), 640, 480, 0), Error);  // wrong size
}

TEST(PixelFormat, RefusesShortOrBrokenBuffers) {
    std::vector<std::uint8_t> buf(10, 0);
    EXPECT_THROW(to_grey(PixelFormat::grey, buf.data(), buf.size(), 4, 4, 4), Error);
    EXPECT_THROW(to_grey(PixelFormat::yuyv, buf.data(), buf.size(), 4, 2, 8), Error);
    EXPECT_THROW(to_grey(PixelFormat::grey, buf.data(), buf.size(), 4, 2, 2), Error);   // stride < row
    EXPECT_THROW(to_grey(PixelFormat::mjpeg, buf.data(), buf.size(), 4, 2, 0), Error);  // not a JPEG
    EXPECT_THROW(to_grey(PixelFormat::mjpeg, buf.data(), 0, 4, 2, 0), Error);
}

TEST(PixelFormat, FourccRoundTrip) {
    for (PixelFormat f : {PixelFormat::grey, PixelFormat::yuyv, PixelFormat::mjpeg}) {
        PixelFormat back = PixelFormat::grey;
        ASSERT_TRUE(pixel_format_from_fourcc(fourcc_of(f), &back));
        EXPECT_EQ(back, f);
    }
    PixelFormat unused;
    EXPECT_FALSE(pixel_format_from_fourcc(0x3231564e /* NV12 */, &unused));
}

}  // namespace
}  // namespace blindnav::drivers
