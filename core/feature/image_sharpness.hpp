#pragma once
// How much fine detail an image keeps: blur (a fast head turn, a smeared lens) removes the finest
// edges first, while the coarse layout of the scene stays. Used to tell a person why tracking
// failed ("image blurred") instead of blaming the place ("no texture", "not in the map").

#include <opencv2/core/mat.hpp>

namespace blindnav::feature {

// Edge contrast at full resolution against the same at a quarter of it, in the direction where it
// is least (motion blur smears one direction only): 4 * mean |dI/dx| / mean |dI_quarter/dx|, the
// smaller of x and y. Sharp indoor and street images give 1.6-3.3; a 9 px smear or a Gaussian of
// 2 px takes them to 0.5-0.8 of that. Meaningful only against other frames of the same walk
// (the value depends on the scene); 0 for an image without contrast at the coarse scale.
double fine_detail(const cv::Mat& grey);

}  // namespace blindnav::feature
