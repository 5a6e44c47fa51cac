#include "core/sim/cutouts.hpp"

#include <cmath>

namespace blindnav::sim {

std::optional<Cutout> find_cutout(const std::string& photo) {
    // Measured by hand on the darknet sample photos in ../shared/photos: person.jpg (640x424), the
    // man in the blue jacket, pixels x 183-283, y 90-380 (feet at 372), 1.75 m tall; dog.jpg
    // (768x576), the sitting dog, x 128-330, y 200-548 (paws at 543), 0.75 m to the top of its head.
    if (photo == "person.jpg")
        return Cutout{cv::Rect2d(183.0 / 640, 90.0 / 424, 100.0 / 640, 290.0 / 424), 1.75 * 290 / 282};
    if (photo == "dog.jpg")
        return Cutout{cv::Rect2d(128.0 / 768, 200.0 / 576, 202.0 / 768, 348.0 / 576), 0.75 * 348 / 343};
    return std::nullopt;
}

cv::Rect cutout_pixels(const Cutout& cutout, cv::Size photo) {
    const cv::Rect r(static_cast<int>(std::lround(cutout.crop.x * photo.width)),
                     static_cast<int>(std::lround(cutout.crop.y * photo.height)),
                     static_cast<int>(std::lround(cutout.crop.width * photo.width)),
                     static_cast<int>(std::lround(cutout.crop.height * photo.height)));
    const cv::Rect inside = r & cv::Rect(0, 0, photo.width, photo.height);
    return inside.area() > 0 ? inside : cv::Rect(0, 0, photo.width, photo.height);
}

}  // namespace blindnav::sim
