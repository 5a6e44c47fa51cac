// The camera sources' state handling, without a camera: a missing device, a device that vanishes
// and comes back, a replay's pacing.
#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <fstream>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "core/common/error.hpp"
#include "drivers/camera/reconnecting_camera.hpp"
#include "drivers/camera/replay_source.hpp"
#include "drivers/camera/v4l2_camera.hpp"

namespace blindnav::drivers {
namespace {

TEST(V4l2Camera, MissingDeviceNamesIt) {
    try {
        V4l2Camera cam({"/dev/blindnav-no-such-video", 640, 480, 30, 4});
        FAIL() << "opened a missing device";
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("/dev/blindnav-no-such-video"), std::string::npos) << e.what();
    }
}

TEST(V4l2Camera, RegularFileIsNotACamera) {
    const std::string path = ::testing::TempDir() + "/not-a-camera";
    std::ofstream(path) << "x";
    EXPECT_THROW(V4l2Camera({path, 640, 480, 30, 4}), Error);
    EXPECT_THROW(V4l2Camera({"/dev/null", 640, 480, 30, 4}), Error);  // a device, not V4L2
}

// A source that gives `frames` frames, then reports the device gone.
class FlakySource final : public FrameSource {
  public:
    explicit FlakySource(int frames) : left_(frames) {}
    CaptureResult next() override {
        if (left_-- <= 0)
            return {SourceStatus::disconnected, {}, "unplugged"};
        CaptureResult r{SourceStatus::frame, {cv::Mat(2, 2, CV_8UC1, cv::Scalar(7)), 0.1, 0, {}}, {}};
        return r;
    }
    std::string describe() const override { return "flaky"; }

  private:
    int left_;
};

TEST(ReconnectingCamera, ComesBackAfterTheDeviceVanishes) {
    int opens = 0;
    std::vector<std::pair<CameraLink, std::string>> changes;
    ReconnectingCamera cam(
        [&]() -> std::unique_ptr<FrameSource> {
            ++opens;
            if (opens == 1 || opens == 3)
                throw Error("no camera yet");  // absent at start, and once while reconnecting
            return std::make_unique<FlakySource>(2);
        },
        0.01, [&](CameraLink l, const std::string& m) { changes.emplace_back(l, m); });
    EXPECT_EQ(cam.link(), CameraLink::waiting);
    int frames = 0;
    std::uint64_t last_sequence = 0;
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(5);
    while (frames < 4 && std::chrono::steady_clock::now() < deadline) {
        const CaptureResult r = cam.next();
        EXPECT_NE(r.status, SourceStatus::disconnected);  // never passed on: the link state says it
        if (r.status == SourceStatus::frame) {
            if (frames > 0) {
                EXPECT_EQ(r.frame.sequence, last_sequence + 1);  // numbered across reconnections
            }
            last_sequence = r.frame.sequence;
            ++frames;
        }
    }
    EXPECT_EQ(frames, 4);
    EXPECT_GE(opens, 4);
    // waiting (absent), connected, waiting (unplugged), [no repeat of the same error], connected
    ASSERT_GE(changes.size(), 4u);
    EXPECT_EQ(changes[0].first, CameraLink::waiting);
    EXPECT_EQ(changes[1].first, CameraLink::connected);
    EXPECT_EQ(changes[2].first, CameraLink::waiting);
    EXPECT_EQ(changes[2].second, "unplugged");
    EXPECT_EQ(changes.back().first, CameraLink::connected);
}

TEST(ReplaySource, PacesFramesByTheirTimestamps) {
    const std::string dir = ::testing::TempDir() + "/replay-seq";
    std::filesystem::create_directories(dir + "/rgb");
    std::ofstream list(dir + "/rgb.txt");
    for (int i = 0; i < 4; ++i) {
        const std::string name = "rgb/" + std::to_string(i) + ".png";
        cv::imwrite(dir + "/" + name, cv::Mat(8, 8, CV_8UC1, cv::Scalar(i * 10)));
        list << 100.0 + 0.1 * i << " " << name << "\n";
    }
    list.close();
    for (bool real_time : {true, false}) {
        ReplaySource src({dir, 30, real_time});
        const auto start = std::chrono::steady_clock::now();
        int n = 0;
        CaptureResult r;
        while ((r = src.next()).status == SourceStatus::frame) {
            EXPECT_DOUBLE_EQ(r.frame.t, 100.0 + 0.1 * n);
            EXPECT_EQ(r.frame.sequence, static_cast<std::uint64_t>(n));
            ++n;
        }
        EXPECT_EQ(r.status, SourceStatus::ended);
        EXPECT_EQ(n, 4);
        const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        if (real_time) {
            EXPECT_GE(s, 0.29);  // three 0.1 s gaps, never early
        }
    }
}

// With colour asked for, a replay of colour images gives the colour frame and the grey one made from
// it; without, grey only (as tracking needs); grey images have no colour to give.
TEST(ReplaySource, GivesColourFramesWhenAskedAndTheImagesHaveThem) {
    const std::string dir = ::testing::TempDir() + "/replay-colour";
    std::filesystem::create_directories(dir + "/colour");
    std::filesystem::create_directories(dir + "/grey");
    cv::Mat colour(6, 8, CV_8UC3, cv::Scalar(20, 120, 220));
    colour.at<cv::Vec3b>(2, 3) = cv::Vec3b(200, 10, 50);
    for (int i = 0; i < 2; ++i) {
        cv::imwrite(dir + "/colour/" + std::to_string(i) + ".png", colour);
        cv::imwrite(dir + "/grey/" + std::to_string(i) + ".png", cv::Mat(6, 8, CV_8UC1, cv::Scalar(90)));
    }
    cv::Mat expected_grey;
    cv::cvtColor(colour, expected_grey, cv::COLOR_BGR2GRAY);

    ReplaySource with({dir + "/colour", 30, false, true});
    CaptureResult r = with.next();
    ASSERT_EQ(r.status, SourceStatus::frame) << r.message;
    ASSERT_EQ(r.frame.bgr.type(), CV_8UC3);
    EXPECT_EQ(cv::norm(r.frame.bgr, colour, cv::NORM_INF), 0);  // PNG is lossless
    ASSERT_EQ(r.frame.grey.type(), CV_8UC1);
    EXPECT_EQ(cv::norm(r.frame.grey, expected_grey, cv::NORM_INF), 0);

    ReplaySource without({dir + "/colour", 30, false, false});
    r = without.next();
    ASSERT_EQ(r.status, SourceStatus::frame);
    EXPECT_TRUE(r.frame.bgr.empty());
    EXPECT_EQ(r.frame.grey.type(), CV_8UC1);

    ReplaySource grey({dir + "/grey", 30, false, true});
    r = grey.next();
    ASSERT_EQ(r.status, SourceStatus::frame);
    EXPECT_TRUE(r.frame.bgr.empty());
    EXPECT_EQ(r.frame.grey.at<std::uint8_t>(0, 0), 90);
}

}  // namespace
}  // namespace blindnav::drivers
