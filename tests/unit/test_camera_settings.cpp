#include "core/camera/camera_settings.hpp"

#include <fstream>
#include <iterator>

#include <gtest/gtest.h>
#include <opencv2/core/persistence.hpp>

#include "core/common/error.hpp"
#include "tests/support/test_support.hpp"

namespace blindnav::camera {
namespace {

void write(const std::string& path, const std::string& text) {
    std::ofstream(path) << text;
}

const char* kOrbSlam2 = R"(%YAML:1.0
Camera.fx: 500.5
Camera.fy: 501.0
Camera.cx: 320.0
Camera.cy: 240.0
Camera.k1: -0.1
Camera.k2: 0.01
Camera.p1: 0.001
Camera.p2: -0.002
Camera.k3: 0.0005
Camera.width: 640
Camera.height: 480
Camera.fps: 25.0
ORBextractor.nFeatures: 1000
ORBextractor.scaleFactor: 1.3
ORBextractor.nLevels: 6
ORBextractor.iniThFAST: 18
ORBextractor.minThFAST: 5
)";

// Expect load to throw, with a message that names both the file and `key`.
void expect_error_naming(const std::string& path, const std::string& key) {
    try {
        load_camera_settings(path);
        FAIL() << "no error for " << key;
    } catch (const Error& e) {
        const std::string m = e.what();
        EXPECT_NE(m.find(path), std::string::npos) << m;
        EXPECT_NE(m.find(key), std::string::npos) << m;
    }
}

TEST(CameraSettings, ReadsOrbSlam2Form) {
    test::TempDir dir;
    write(dir.file("cam.yaml"), kOrbSlam2);
    const CameraSettings s = load_camera_settings(dir.file("cam.yaml"));
    EXPECT_DOUBLE_EQ(s.camera.fx(), 500.5);
    EXPECT_DOUBLE_EQ(s.camera.fy(), 501.0);
    EXPECT_DOUBLE_EQ(s.camera.cx(), 320.0);
    EXPECT_DOUBLE_EQ(s.camera.cy(), 240.0);
    EXPECT_DOUBLE_EQ(s.camera.distortion().k1, -0.1);
    EXPECT_DOUBLE_EQ(s.camera.distortion().p2, -0.002);
    EXPECT_DOUBLE_EQ(s.camera.distortion().k3, 0.0005);
    EXPECT_EQ(s.camera.width(), 640);
    EXPECT_EQ(s.camera.height(), 480);
    EXPECT_DOUBLE_EQ(s.fps, 25.0);
    EXPECT_EQ(s.orb.n_features, 1000);
    EXPECT_DOUBLE_EQ(s.orb.scale_factor, 1.3);
    EXPECT_EQ(s.orb.n_levels, 6);
    EXPECT_EQ(s.orb.ini_th_fast, 18);
    EXPECT_EQ(s.orb.min_th_fast, 5);
}

TEST(CameraSettings, ReadsOrbSlam3Form) {
    test::TempDir dir;
    write(dir.file("cam.yaml"), R"(%YAML:1.0
Camera.type: "PinHole"
Camera1.fx: 458.654
Camera1.fy: 457.296
Camera1.cx: 367.215
Camera1.cy: 248.375
Camera1.k1: -0.28340811
Camera1.k2: 0.07395907
Camera1.p1: 0.00019359
Camera1.p2: 1.76187114e-05
Camera.width: 752
Camera.height: 480
Camera.fps: 20
)");
    const CameraSettings s = load_camera_settings(dir.file("cam.yaml"));
    EXPECT_DOUBLE_EQ(s.camera.fx(), 458.654);
    EXPECT_DOUBLE_EQ(s.camera.cy(), 248.375);
    EXPECT_DOUBLE_EQ(s.camera.distortion().k1, -0.28340811);
    EXPECT_DOUBLE_EQ(s.camera.distortion().k3, 0.0);
    EXPECT_EQ(s.camera.width(), 752);
    EXPECT_DOUBLE_EQ(s.fps, 20.0);
    EXPECT_EQ(s.orb.n_features, 2000);  // defaults when ORBextractor.* is absent
    EXPECT_EQ(s.orb.n_levels, 8);
}

TEST(CameraSettings, ReadsOpenCvCalibrationOutput) {
    test::TempDir dir;
    {
        cv::FileStorage fs(dir.file("calib.yaml"), cv::FileStorage::WRITE);
        fs << "image_width" << 1280 << "image_height" << 720;
        fs << "camera_matrix" << (cv::Mat_<double>(3, 3) << 900, 0, 640.5, 0, 905, 360.25, 0, 0, 1);
        fs << "distortion_coefficients" << (cv::Mat_<double>(5, 1) << 0.1, -0.2, 0.001, 0.002, 0.05);
    }
    const CameraSettings s = load_camera_settings(dir.file("calib.yaml"));
    EXPECT_DOUBLE_EQ(s.camera.fx(), 900);
    EXPECT_DOUBLE_EQ(s.camera.fy(), 905);
    EXPECT_DOUBLE_EQ(s.camera.cx(), 640.5);
    EXPECT_DOUBLE_EQ(s.camera.cy(), 360.25);
    EXPECT_DOUBLE_EQ(s.camera.distortion().k2, -0.2);
    EXPECT_DOUBLE_EQ(s.camera.distortion().k3, 0.05);
    EXPECT_EQ(s.camera.width(), 1280);
}

TEST(CameraSettings, ReadsTheSharedKittiFile) {
    const auto path = test::shared_path("data/kitti07_first160/camera.yaml");
    if (path.empty())
        GTEST_SKIP() << "shared/data/kitti07_first160 is absent: skipping";
    const CameraSettings s = load_camera_settings(path.string());
    EXPECT_DOUBLE_EQ(s.camera.fx(), 707.0912);
    EXPECT_DOUBLE_EQ(s.camera.cx(), 601.8873);
    EXPECT_EQ(s.camera.width(), 1226);
    EXPECT_EQ(s.camera.height(), 370);
    EXPECT_DOUBLE_EQ(s.fps, 10.0);
    EXPECT_EQ(s.orb.n_features, 2000);
}

TEST(CameraSettings, SaveLoadRoundTrip) {
    test::TempDir dir;
    write(dir.file("a.yaml"), kOrbSlam2);
    const CameraSettings a = load_camera_settings(dir.file("a.yaml"));
    save_camera_settings(a, dir.file("b.yaml"));
    const CameraSettings b = load_camera_settings(dir.file("b.yaml"));
    EXPECT_EQ(a.camera.fx(), b.camera.fx());
    EXPECT_EQ(a.camera.cy(), b.camera.cy());
    EXPECT_EQ(a.camera.distortion().p1, b.camera.distortion().p1);
    EXPECT_EQ(a.camera.distortion().k3, b.camera.distortion().k3);
    EXPECT_EQ(a.fps, b.fps);
    EXPECT_EQ(a.orb.scale_factor, b.orb.scale_factor);
    EXPECT_EQ(a.orb.min_th_fast, b.orb.min_th_fast);
    EXPECT_EQ(b.readout_s, 0.0);  // a global shutter unless the file says otherwise
    // A rolling shutter's readout round-trips; a global shutter's file does not name it.
    std::ifstream written(dir.file("b.yaml"));
    const std::string text((std::istreambuf_iterator<char>(written)), std::istreambuf_iterator<char>());
    EXPECT_EQ(text.find("readout"), std::string::npos);
    CameraSettings rolling = a;
    rolling.readout_s = 0.0275;
    save_camera_settings(rolling, dir.file("c.yaml"));
    EXPECT_EQ(load_camera_settings(dir.file("c.yaml")).readout_s, 0.0275);
}

TEST(CameraSettings, ClearErrors) {
    test::TempDir dir;
    const std::string path = dir.file("bad.yaml");
    auto with = [&](const std::string& from, const std::string& to) {
        std::string text = kOrbSlam2;
        const auto at = text.find(from);
        ASSERT_NE(at, std::string::npos);
        text.replace(at, from.size(), to);
        write(path, text);
    };
    with("Camera.fx: 500.5\n", "");
    expect_error_naming(path, "Camera.fx");
    with("Camera.fx: 500.5", "Camera.fx: -3");
    expect_error_naming(path, "focal length");
    with("Camera.cx: 320.0", "Camera.cx: 900");
    expect_error_naming(path, "principal point");
    with("Camera.fx: 500.5", "Camera.fx: 500.5\nCamera.type: \"KannalaBrandt8\"");
    expect_error_naming(path, "Camera.type");
    with("Camera.fx: 500.5", "Camera.fx: abc");
    expect_error_naming(path, "Camera.fx");
    with("ORBextractor.nLevels: 6", "ORBextractor.nLevels: 0");
    expect_error_naming(path, "ORBextractor.nLevels");
    with("Camera.fx: 500.5", "Camera.fx: 500.5\nCamera.readout: 0.5");  // longer than a frame at 30 fps
    expect_error_naming(path, "Camera.readout");
    with("Camera.fx: 500.5", "Camera.fx: 500.5\nCamera.readout: -0.01");
    expect_error_naming(path, "Camera.readout");
    with("Camera.width: 640", "Camera.width: 64.5");
    expect_error_naming(path, "Camera.width");
    write(path, "this: [is not: valid");
    expect_error_naming(path, "YAML");
    expect_error_naming(dir.file("missing.yaml"), "cannot open");
}

}  // namespace
}  // namespace blindnav::camera
