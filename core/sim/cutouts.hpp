#pragma once
// Life-size cut-outs of the shared photos' subjects (a person, a dog). An obstacle board that shows
// a whole photo shrunk to its width carries a person 0.3 m tall, which no detector finds from the
// distances a walker needs warning at; a cut-out board is as large as the subject it shows and stands
// on the subject's feet, like the people and dogs a blind walker meets.
#include <optional>
#include <string>

#include <opencv2/core.hpp>

namespace blindnav::sim {

struct Cutout {
    // The crop around the subject, as fractions of the photo's width and height (a downscaled copy
    // of the photo crops the same); its bottom edge is just below the subject's feet.
    cv::Rect2d crop;
    double height_m = 0;  // real height of the crop: the subject's height and a small margin
};

// The cut-out of a photo by file name ("person.jpg", "dog.jpg"), if the simulator knows one.
std::optional<Cutout> find_cutout(const std::string& photo);

// The crop's pixels of `photo` (the full photo when the crop falls outside it).
cv::Rect cutout_pixels(const Cutout& cutout, cv::Size photo);

}  // namespace blindnav::sim
