#pragma once
// One interface over the camera sequences users have: TUM RGB-D, KITTI odometry, EuRoC, a plain
// folder of images, or a video file. Each yields (timestamp in seconds, 8-bit grey image) in order.

#include <memory>
#include <optional>
#include <string>

#include <opencv2/core/mat.hpp>

namespace blindnav::io {

struct SequenceImage {
    double t = 0;        // seconds
    cv::Mat grey;        // CV_8UC1
    cv::Mat bgr;         // CV_8UC3, only when colour was asked for and the image has it
    std::string origin;  // file name or "video:frame N", for messages
};

enum class SequenceLayout { tum, kitti, euroc, image_folder, video };

const char* to_string(SequenceLayout layout);

struct SequenceOptions {
    double fps = 0;  // for image folders (required there) and videos without container stamps
    // Also keep the colour image (for the detector, trained on colour). The grey image is the same
    // either way: converted from the colour with cv::cvtColor, as the synthetic routes are.
    bool colour = false;
};

class ImageSequence {
  public:
    virtual ~ImageSequence() = default;
    // The next image, or nothing at the end. A missing or unreadable image throws blindnav::Error
    // naming it: a sequence with holes must not look like a short one.
    virtual std::optional<SequenceImage> next() = 0;
    // Number of images when known in advance (0 when not, e.g. some videos).
    virtual std::size_t size() const = 0;
    virtual SequenceLayout layout() const = 0;

    void set_colour(bool colour) { colour_ = colour; }

  protected:
    bool colour_ = false;
};

// Detects the layout of `path` and opens it. Throws blindnav::Error when nothing fits.
std::unique_ptr<ImageSequence> open_image_sequence(const std::string& path,
                                                   const SequenceOptions& options = {});

}  // namespace blindnav::io
