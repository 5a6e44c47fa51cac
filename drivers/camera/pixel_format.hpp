#pragma once
// Camera buffer layouts the V4L2 driver negotiates, converted to the 8-bit grey image SLAM uses (and
// to colour for the detector).
// Kept apart from the device code so it can be tested on captured buffers without a camera.

#include <cstddef>
#include <cstdint>
#include <string>

#include <opencv2/core/mat.hpp>

namespace blindnav::drivers {

enum class PixelFormat { grey, yuyv, mjpeg };

const char* to_string(PixelFormat format);
// From a V4L2 fourcc; nothing for a layout we cannot convert.
bool pixel_format_from_fourcc(std::uint32_t fourcc, PixelFormat* format);
std::uint32_t fourcc_of(PixelFormat format);

// `bytes` of one buffer, rows `stride` bytes apart (uncompressed formats). Throws blindnav::Error on a
// buffer too small for its size, or a JPEG that does not decode to width x height.
cv::Mat to_grey(PixelFormat format, const std::uint8_t* data, std::size_t bytes, int width, int height,
                std::size_t stride);

// The same buffer in colour (CV_8UC3, BGR) for the detector, which was trained on colour photos;
// an empty image for a GREY camera. Throws as to_grey does.
cv::Mat to_bgr(PixelFormat format, const std::uint8_t* data, std::size_t bytes, int width, int height,
               std::size_t stride);

}  // namespace blindnav::drivers
