#pragma once
// JPEG through libjpeg-turbo, without OpenCV's imgcodecs (see image_file.hpp for why): camera
// MJPEG frames, photos, JPEG sequences.

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>

#include <opencv2/core/mat.hpp>

namespace blindnav::io {

enum class JpegOutput {
    as_stored,  // grey for a grey JPEG, BGR for a colour one (imread's IMREAD_ANYCOLOR)
    grey,       // the luma as decoded (imdecode's IMREAD_GRAYSCALE)
    bgr,        // IMREAD_COLOR
};

// Decodes a JPEG held in memory and turns it upright by its EXIF orientation, as imread does.
// Nothing (with `why` set) when the data is not a JPEG this decoder reads (CMYK, arithmetic
// coded, 12-bit, or corrupt); a truncated frame decodes with its missing part grey, as
// libjpeg does, and `why` says so.
std::optional<cv::Mat> decode_jpeg(const std::uint8_t* data, std::size_t bytes, JpegOutput output,
                                   std::string* why);

// 8-bit grey or BGR, at `quality` (0-100). Throws blindnav::Error naming the file.
void write_jpeg(const std::string& path, const cv::Mat& image, int quality = 95);

}  // namespace blindnav::io
