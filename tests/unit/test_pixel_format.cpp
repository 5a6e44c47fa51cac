// Camera buffer conversion, on hand-built buffers as a V4L2 driver delivers them.
#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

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

// Colour for the detector. BT.601 studio-range YUV of known colours, two pixels per 4 bytes, rows
// padded with bytes that must not leak in: red (81, 90, 240), white (235, 128, 128), blue (41, 240, 110).
TEST(PixelFormat, YuyvGivesTheColours) {
    const int w = 6, h = 3;
    const std::size_t stride = 16;  // 12 bytes of pixels, 4 of padding
    const std::uint8_t yuv[3][3] = {{81, 90, 240}, {235, 128, 128}, {41, 240, 110}};
    std::vector<std::uint8_t> buf(stride * h, 0xEE);
    for (int y = 0; y < h; ++y) {
        for (int x = 0; x < w; x += 2) {
            const std::uint8_t* c = yuv[y];  // one colour per row
            std::uint8_t* p = &buf[static_cast<std::size_t>(y) * stride + static_cast<std::size_t>(2 * x)];
            p[0] = c[0];
            p[1] = c[1];
            p[2] = c[0];
            p[3] = c[2];
        }
    }
    const cv::Mat bgr = to_bgr(PixelFormat::yuyv, buf.data(), buf.size(), w, h, stride);
    ASSERT_EQ(bgr.type(), CV_8UC3);
    ASSERT_EQ(bgr.size(), cv::Size(w, h));
    const cv::Vec3b expected[3] = {{0, 0, 255}, {255, 255, 255}, {255, 0, 0}};  // B, G, R
    for (int y = 0; y < h; ++y) {
        for (int x = 0; x < w; ++x) {
            for (int c = 0; c < 3; ++c)
                EXPECT_NEAR(bgr.at<cv::Vec3b>(y, x)[c], expected[y][c], 12) << "row " << y << " col " << x;
        }
    }
    // The luma of the same buffer is the grey image SLAM gets.
    const cv::Mat grey = to_grey(PixelFormat::yuyv, buf.data(), buf.size(), w, h, stride);
    EXPECT_EQ(grey.at<std::uint8_t>(1, 3), 235);
    // Too short a buffer is refused, as for grey.
    EXPECT_THROW(to_bgr(PixelFormat::yuyv, buf.data(), stride * (h - 1), w, h, stride), Error);
}

TEST(PixelFormat, MjpegColourDecodesOnceAndAGreyCameraHasNone) {
    cv::Mat image(48, 64, CV_8UC3);
    for (int y = 0; y < image.rows; ++y)
        for (int x = 0; x < image.cols; ++x)
            image.at<cv::Vec3b>(y, x) =
                cv::Vec3b(static_cast<std::uint8_t>(4 * x), 60, static_cast<std::uint8_t>(5 * y));
    std::vector<std::uint8_t> jpeg;
    cv::imencode(".jpg", image, jpeg, {cv::IMWRITE_JPEG_QUALITY, 95});
    const cv::Mat bgr = to_bgr(PixelFormat::mjpeg, jpeg.data(), jpeg.size(), 64, 48, 0);
    ASSERT_EQ(bgr.type(), CV_8UC3);
    cv::Mat diff;
    cv::absdiff(bgr, image, diff);
    EXPECT_LT(cv::mean(diff)[0] + cv::mean(diff)[1] + cv::mean(diff)[2], 3 * 4.0);         // JPEG is lossy
    EXPECT_THROW(to_bgr(PixelFormat::mjpeg, jpeg.data(), jpeg.size(), 32, 48, 0), Error);  // wrong size
    std::vector<std::uint8_t> grey_buf(64 * 48, 100);
    EXPECT_TRUE(to_bgr(PixelFormat::grey, grey_buf.data(), grey_buf.size(), 64, 48, 64).empty());
}

}  // namespace
}  // namespace blindnav::drivers
