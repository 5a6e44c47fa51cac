#include "core/io/image_file.hpp"

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <vector>

#include <opencv2/imgproc.hpp>

#include "core/common/error.hpp"
#include "core/io/jpeg_codec.hpp"
#include "core/io/opencv_media.hpp"
#include "core/io/png_codec.hpp"

namespace blindnav::io {
namespace {

std::vector<std::uint8_t> file_bytes(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    if (!in)
        throw Error(path + ": missing or unreadable image (" + std::strerror(errno) + ")");
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

std::string lower_extension(const std::string& path) {
    std::string ext = std::filesystem::path(path).extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
    return ext;
}

}  // namespace

cv::Mat read_image(const std::string& path) {
    const std::vector<std::uint8_t> bytes = file_bytes(path);
    // By content, not by name: a mislabelled file still reads.
    static constexpr std::uint8_t kPngSignature[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1A, '\n'};
    if (bytes.size() >= 8 && std::equal(kPngSignature, kPngSignature + 8, bytes.begin()))
        return decode_png(bytes.data(), bytes.size(), path);
    if (bytes.size() >= 2 && bytes[0] == 0xFF && bytes[1] == 0xD8) {
        std::string why;
        if (auto image = decode_jpeg(bytes.data(), bytes.size(), JpegOutput::as_stored, &why))
            return *image;
        // CMYK and the like: OpenCV's decoder may read them. If not, libjpeg's reason is the one to give.
        cv::Mat image;
        try {
            image = opencv_media().read_image(path);
        } catch (const Error&) {
        }
        if (image.empty())
            throw Error(path + ": not a readable JPEG (" + why + ")");
        return image;
    }
    if (bytes.empty())
        throw Error(path + ": empty image file");
    cv::Mat image = opencv_media().read_image(path);
    if (image.empty())
        throw Error(path + ": missing or unreadable image");
    return image;
}

cv::Mat read_colour_image(const std::string& path) {
    cv::Mat image = read_image(path);
    if (image.depth() != CV_8U)
        image.convertTo(image, CV_8U, 1.0 / 256);
    if (image.channels() == 1)
        cv::cvtColor(image, image, cv::COLOR_GRAY2BGR);
    return image;
}

void write_image(const std::string& path, const cv::Mat& image, int png_compression) {
    const std::string ext = lower_extension(path);
    if (ext == ".png")
        return write_png(path, image, png_compression);
    if (ext == ".jpg" || ext == ".jpeg")
        return write_jpeg(path, image);
    if (!opencv_media().write_image(path, image))
        throw Error(path + ": cannot write an image there (unknown extension or unwritable)");
}

}  // namespace blindnav::io
