#pragma once
// PNG files through libpng, without OpenCV's imgcodecs (see image_file.hpp for why).

#include <cstddef>
#include <cstdint>
#include <string>

#include <opencv2/core/mat.hpp>

namespace blindnav::io {

// A PNG file's bytes, its samples as stored, as OpenCV's imread(IMREAD_ANYCOLOR | IMREAD_ANYDEPTH) gives
// them: grey or BGR, 8 or 16 bits (host order), palettes expanded, bit depths under 8 widened, alpha dropped
// (not composed), no gamma applied. Throws blindnav::Error naming `path`.
cv::Mat decode_png(const std::uint8_t* data, std::size_t bytes, const std::string& path);

// 8- or 16-bit grey, BGR or BGRA. `compression` is zlib's level, 0-9 (1: fast, for rendered
// sequences). Written to `path` directly (callers that need atomicity rename). Throws
// blindnav::Error naming the file.
void write_png(const std::string& path, const cv::Mat& image, int compression = 6);

}  // namespace blindnav::io
