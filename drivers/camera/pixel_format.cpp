#include "drivers/camera/pixel_format.hpp"

#include <optional>
#include <string>

#include <opencv2/imgproc.hpp>

#include "core/common/error.hpp"
#include "core/io/jpeg_codec.hpp"

namespace blindnav::drivers {
namespace {

constexpr std::uint32_t fourcc(char a, char b, char c, char d) {
    return static_cast<std::uint32_t>(a) | (static_cast<std::uint32_t>(b) << 8) |
           (static_cast<std::uint32_t>(c) << 16) | (static_cast<std::uint32_t>(d) << 24);
}

}  // namespace

const char* to_string(PixelFormat format) {
    switch (format) {
        case PixelFormat::grey:
            return "GREY";
        case PixelFormat::yuyv:
            return "YUYV";
        case PixelFormat::mjpeg:
            return "MJPG";
    }
    return "?";
}

std::uint32_t fourcc_of(PixelFormat format) {
    switch (format) {
        case PixelFormat::grey:
            return fourcc('G', 'R', 'E', 'Y');
        case PixelFormat::yuyv:
            return fourcc('Y', 'U', 'Y', 'V');
        case PixelFormat::mjpeg:
            return fourcc('M', 'J', 'P', 'G');
    }
    return 0;
}

bool pixel_format_from_fourcc(std::uint32_t code, PixelFormat* format) {
    for (PixelFormat f : {PixelFormat::grey, PixelFormat::yuyv, PixelFormat::mjpeg}) {
        if (fourcc_of(f) == code) {
            *format = f;
            return true;
        }
    }
    return false;
}

namespace {

void check_uncompressed(PixelFormat format, std::size_t bytes, std::size_t w, std::size_t h,
                        std::size_t stride) {
    const std::size_t row = w * (format == PixelFormat::grey ? 1 : 2);
    if (stride < row || bytes < stride * (h - 1) + row) {
        throw Error(std::string("camera buffer: ") + to_string(format) + " " + std::to_string(w) + "x" +
                    std::to_string(h) + " needs " + std::to_string(stride * (h - 1) + row) + " bytes, got " +
                    std::to_string(bytes));
    }
}

cv::Mat decode_jpeg(const std::uint8_t* data, std::size_t bytes, int width, int height, io::JpegOutput mode) {
    if (bytes == 0)
        throw Error("camera buffer: empty JPEG frame");
    std::string why;
    std::optional<cv::Mat> image = io::decode_jpeg(data, bytes, mode, &why);
    if (!image)
        throw Error("camera buffer: a JPEG frame does not decode (" + why + ")");
    const cv::Mat& decoded = *image;
    if (decoded.cols != width || decoded.rows != height) {
        throw Error("camera buffer: JPEG frame is " + std::to_string(decoded.cols) + "x" +
                    std::to_string(decoded.rows) + ", expected " + std::to_string(width) + "x" +
                    std::to_string(height));
    }
    return decoded;
}

}  // namespace

cv::Mat to_grey(PixelFormat format, const std::uint8_t* data, std::size_t bytes, int width, int height,
                std::size_t stride) {
    if (width <= 0 || height <= 0)
        throw Error("camera buffer: bad size " + std::to_string(width) + "x" + std::to_string(height));
    const auto w = static_cast<std::size_t>(width);
    const auto h = static_cast<std::size_t>(height);
    cv::Mat grey(height, width, CV_8UC1);
    switch (format) {
        case PixelFormat::grey:
        case PixelFormat::yuyv: {
            const std::size_t bytes_per_pixel = format == PixelFormat::grey ? 1 : 2;
            check_uncompressed(format, bytes, w, h, stride);
            for (std::size_t y = 0; y < h; ++y) {
                const std::uint8_t* src = data + y * stride;
                std::uint8_t* dst = grey.ptr<std::uint8_t>(static_cast<int>(y));
                if (bytes_per_pixel == 1) {
                    std::copy(src, src + w, dst);
                } else {
                    for (std::size_t x = 0; x < w; ++x)
                        dst[x] = src[2 * x];  // Y0 U Y1 V: luma is every other byte
                }
            }
            return grey;
        }
        case PixelFormat::mjpeg:
            return decode_jpeg(data, bytes, width, height, io::JpegOutput::grey);
    }
    throw Error("camera buffer: unknown pixel format");
}

cv::Mat to_bgr(PixelFormat format, const std::uint8_t* data, std::size_t bytes, int width, int height,
               std::size_t stride) {
    if (width <= 0 || height <= 0)
        throw Error("camera buffer: bad size " + std::to_string(width) + "x" + std::to_string(height));
    switch (format) {
        case PixelFormat::grey:
            return {};
        case PixelFormat::yuyv: {
            check_uncompressed(format, bytes, static_cast<std::size_t>(width),
                               static_cast<std::size_t>(height), stride);
            const cv::Mat packed(height, width, CV_8UC2, const_cast<std::uint8_t*>(data), stride);
            cv::Mat bgr;
            cv::cvtColor(packed, bgr, cv::COLOR_YUV2BGR_YUYV);
            return bgr;
        }
        case PixelFormat::mjpeg:
            return decode_jpeg(data, bytes, width, height, io::JpegOutput::bgr);
    }
    throw Error("camera buffer: unknown pixel format");
}

}  // namespace blindnav::drivers
