// feature::fine_detail on rendered walk frames: blur of every kind lowers it, in any direction,
// and an image without contrast gives 0.

#include "core/feature/image_sharpness.hpp"

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include "core/sim/route.hpp"
#include "core/sim/simulation.hpp"

namespace blindnav::feature {
namespace {

cv::Mat frame_of(sim::Simulation& sim, std::size_t i) {
    cv::Mat grey;
    cv::cvtColor(sim.frame(sim::Pass::record, i).bgr, grey, cv::COLOR_BGR2GRAY);
    return grey;
}

TEST(FineDetail, BlurOfEveryKindLowersIt) {
    sim::SceneSpec spec;
    spec.route = sim::named_route("L");
    spec.seed = 4;
    sim::Simulation sim(spec, {}, sim::PhotoLibrary{});  // procedural textures
    const cv::Mat diagonal = cv::Mat::eye(9, 9, CV_32F) / 9.0;
    for (std::size_t i : {0u, 60u, 120u, 200u}) {
        const cv::Mat sharp = frame_of(sim, i);
        const double d = fine_detail(sharp);
        EXPECT_GT(d, 1.2) << "frame " << i;
        cv::Mat smear_x, smear_y, smear_diagonal, defocus;
        cv::blur(sharp, smear_x, cv::Size(9, 1));
        cv::blur(sharp, smear_y, cv::Size(1, 9));
        cv::filter2D(sharp, smear_diagonal, -1, diagonal);
        cv::GaussianBlur(sharp, defocus, cv::Size(), 2.0);
        for (const cv::Mat* blurred : {&smear_x, &smear_y, &smear_diagonal, &defocus})
            EXPECT_LT(fine_detail(*blurred), 0.8 * d) << "frame " << i;
        // A small shift of the view (the next frame) keeps it near: the measure is of the image's
        // sharpness, not of what it shows.
        EXPECT_NEAR(fine_detail(frame_of(sim, i + 1)) / d, 1.0, 0.2) << "frame " << i;
    }
}

TEST(FineDetail, NoContrastGivesZero) {
    EXPECT_EQ(fine_detail(cv::Mat(480, 640, CV_8U, cv::Scalar(128))), 0.0);
    EXPECT_EQ(fine_detail(cv::Mat(480, 640, CV_8U, cv::Scalar(0))), 0.0);
}

}  // namespace
}  // namespace blindnav::feature
