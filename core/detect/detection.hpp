#pragma once
// One detected object, in pixels of the image it was found in.

#include <string>

#include <opencv2/core/types.hpp>

namespace blindnav::detect {

struct Detection {
    int class_id = 0;
    std::string label;
    float score = 0;  // objectness x class probability
    cv::Rect2f box;   // x, y, width, height in image pixels
};

}  // namespace blindnav::detect
