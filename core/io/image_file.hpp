#pragma once
// Image files. PNG and JPEG, which every sequence the project records or replays, the detector's
// photos and camera MJPEG frames are, are read and written here through libpng and libjpeg-turbo
// (png_codec.hpp, jpeg_codec.hpp); other formats go to OpenCV's imgcodecs, loaded as a plugin
// when first needed (opencv_media.hpp).
//
// Why not imgcodecs for all: Debian builds it with GDAL, GDCM, OpenEXR, Poppler and more, and
// videoio with FFmpeg and GStreamer. Linking the two loads 218 more shared libraries and costs
// every process 54 MB of resident memory before it reads a pixel (measured 2026-12-22: a program
// linking OpenCV's core, imgproc, calib3d, features2d, dnn and Ceres holds 15 MB; with imgcodecs
// 53 MB; with videoio too 69 MB). A recording of an 800-frame route peaked at 283-319 MB against
// the 300 MB bar, and the daemon on the glasses never needs those formats.

#include <string>

#include <opencv2/core/mat.hpp>

namespace blindnav::io {

// As cv::imread(path, IMREAD_ANYCOLOR | IMREAD_ANYDEPTH): grey or BGR, 8 or 16 bits, upright by
// EXIF. Throws blindnav::Error naming the file when it is missing or cannot be decoded.
cv::Mat read_image(const std::string& path);

// As cv::imread(path, IMREAD_COLOR): 8-bit BGR whatever the file holds, grey repeated in the three
// channels. 16-bit samples are rounded to the nearest level, where imread truncates: at most one
// level apart. Throws as read_image does.
cv::Mat read_colour_image(const std::string& path);

// By the file's extension: .png (zlib level `png_compression`), .jpg/.jpeg (quality 95), others
// through OpenCV. Throws blindnav::Error naming the file.
void write_image(const std::string& path, const cv::Mat& image, int png_compression = 6);

}  // namespace blindnav::io
