// The plugin behind io::opencv_media(): OpenCV's imgcodecs and videoio, dlopen()ed on first use.

#include <opencv2/imgcodecs.hpp>
#include <opencv2/videoio.hpp>

#include "core/io/opencv_media.hpp"

namespace {

class CaptureReader final : public blindnav::io::VideoReader {
  public:
    explicit CaptureReader(cv::VideoCapture capture) : capture_(std::move(capture)) {}
    bool read(cv::Mat& frame) override { return capture_.read(frame) && !frame.empty(); }
    double position_ms() override { return capture_.get(cv::CAP_PROP_POS_MSEC); }
    double fps() override { return capture_.get(cv::CAP_PROP_FPS); }
    double frame_count() override { return capture_.get(cv::CAP_PROP_FRAME_COUNT); }

  private:
    cv::VideoCapture capture_;
};

class Media final : public blindnav::io::OpenCvMedia {
  public:
    cv::Mat read_image(const std::string& path) override {
        // Any depth and channel count, EXIF orientation applied (IMREAD_UNCHANGED would skip it).
        return cv::imread(path, cv::IMREAD_ANYCOLOR | cv::IMREAD_ANYDEPTH);
    }
    bool write_image(const std::string& path, const cv::Mat& image) override {
        return cv::imwrite(path, image);
    }
    std::unique_ptr<blindnav::io::VideoReader> open_video(const std::string& path) override {
        cv::VideoCapture capture;
        if (!capture.open(path))
            return nullptr;
        return std::make_unique<CaptureReader>(std::move(capture));
    }
};

}  // namespace

extern "C" __attribute__((visibility("default"))) blindnav::io::OpenCvMedia* blindnav_opencv_media() {
    static Media media;
    return &media;
}
