// `blindnav sim` as a user runs it: the folder it writes is a TUM sequence our own readers take,
// and the same seed gives the same bytes.

#include <fstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "core/camera/camera_settings.hpp"
#include "core/io/image_sequence.hpp"
#include "core/io/trajectory_io.hpp"
#include "tests/support/test_support.hpp"

namespace blindnav {
namespace {

const std::string kExe = BLINDNAV_EXE;

class CliSim : public ::testing::Test {
  protected:
    void SetUp() override {
        std::ofstream(dir_.file("short.json"))
            << R"({"name": "short", "route": [[0,0],[0,4],[-1.5,5.5]], "seed": 5,
            "walker": {"excursions": [{"start_m": 2.0, "duration_s": 2.0, "offset_m": 0.85}]}})";
    }
    test::TempDir dir_;
};

TEST_F(CliSim, WritesATumFolderPerPassThatOurReadersTake) {
    const auto r = test::run_command(
        kExe + " sim --scene " + dir_.file("short.json") + " --out " + dir_.file("a"), true);
    ASSERT_EQ(r.exit_code, 0) << r.out;
    const auto summary = nlohmann::json::parse(test::last_line(r.out));
    EXPECT_GT(summary.at("fps").get<double>(), 0);
    EXPECT_NE(r.out.find("100%"), std::string::npos) << "no progress shown";
    for (const char* pass : {"record", "navigate"}) {
        const std::string d = dir_.file(std::string("a/") + pass);
        auto seq = io::open_image_sequence(d);
        EXPECT_EQ(seq->layout(), io::SequenceLayout::tum);
        const io::Trajectory gt = io::read_trajectory(d + "/groundtruth.txt");
        ASSERT_EQ(seq->size(), gt.size()) << pass;
        const auto first = seq->next();
        EXPECT_EQ(first->grey.cols, 640);
        EXPECT_EQ(first->grey.rows, 480);
        EXPECT_DOUBLE_EQ(first->t, gt[0].t);
        const auto cam = camera::load_camera_settings(d + "/camera.yaml");
        EXPECT_DOUBLE_EQ(cam.camera.fx(), 525);
        EXPECT_DOUBLE_EQ(cam.fps, 30);
        std::ifstream scene_file(d + "/scene.json");
        const auto scene = nlohmann::json::parse(scene_file);
        EXPECT_EQ(scene.at("frames").size(), gt.size());
        EXPECT_EQ(scene.at("pass"), pass);
        EXPECT_DOUBLE_EQ(scene.at("eye_height").get<double>(), 1.6);
        if (std::string(pass) == "navigate") {
            EXPECT_EQ(scene.at("excursions").size(), 1u);
            int off = 0;
            for (const auto& f : scene.at("frames"))
                off += f.at("off_route").get<bool>();
            EXPECT_GT(off, 10);
        }
    }
}

TEST_F(CliSim, SameSeedSameBytes) {
    for (const char* out : {"a", "b"}) {
        const auto r = test::run_command(
            kExe + " sim --scene " + dir_.file("short.json") + " --pass navigate --out " + dir_.file(out),
            true);
        ASSERT_EQ(r.exit_code, 0) << r.out;
    }
    for (const char* f : {"navigate/rgb/000000.png", "navigate/rgb/000050.png", "navigate/groundtruth.txt",
                          "navigate/scene.json", "navigate/camera.yaml", "navigate/rgb.txt"}) {
        EXPECT_EQ(test::read_file(dir_.file(std::string("a/") + f)),
                  test::read_file(dir_.file(std::string("b/") + f)))
            << f;
    }
}

TEST_F(CliSim, BadSceneIsAClearError) {
    std::ofstream(dir_.file("bad.json")) << R"({"route": [[0,0]]})";
    const auto r =
        test::run_command(kExe + " sim --scene " + dir_.file("bad.json") + " --out " + dir_.file("c"), true);
    EXPECT_NE(r.exit_code, 0);
    EXPECT_NE(r.out.find("route"), std::string::npos) << r.out;
}

}  // namespace
}  // namespace blindnav
