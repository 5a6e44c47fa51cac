#pragma once
// OpenCV's imgcodecs and videoio, loaded only when a file needs them: a video, or an image in a
// format other than PNG and JPEG (which image_file.hpp reads itself). They come as a plugin
// (libblindnav_opencv_media.so) that the binaries do not link: see image_file.hpp for why.

#include <memory>
#include <string>

#include <opencv2/core/mat.hpp>

namespace blindnav::io {

class VideoReader {
  public:
    virtual ~VideoReader() = default;
    virtual bool read(cv::Mat& frame) = 0;  // false at the end
    virtual double position_ms() = 0;       // the container's stamp of the last frame read, 0 if none
    virtual double fps() = 0;               // 0 when the container does not say
    virtual double frame_count() = 0;       // 0 when the container does not say
};

class OpenCvMedia {
  public:
    virtual ~OpenCvMedia() = default;
    // cv::imread(path, IMREAD_ANYCOLOR | IMREAD_ANYDEPTH); empty when it cannot be read.
    virtual cv::Mat read_image(const std::string& path) = 0;
    virtual bool write_image(const std::string& path, const cv::Mat& image) = 0;  // cv::imwrite
    // Nothing when OpenCV cannot open it.
    virtual std::unique_ptr<VideoReader> open_video(const std::string& path) = 0;
};

// Loads the plugin on first use (thread-safe). Throws blindnav::Error naming what it looked for.
OpenCvMedia& opencv_media();

}  // namespace blindnav::io
