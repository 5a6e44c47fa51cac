// `blindnav record` then `blindnav verify`, as a helper runs them: a short synthetic route is mapped,
// the map file is written, the navigate walk is verified in it; bad inputs give clear errors and
// never replace a good map.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include <gtest/gtest.h>
#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "tests/support/test_support.hpp"

namespace blindnav {
namespace {

const std::string kExe = BLINDNAV_EXE;

class CliRecordVerify : public ::testing::Test {
  protected:
    static void SetUpTestSuite() {
        dir_ = new test::TempDir();
        std::ofstream(dir_->file("route.json"))
            << R"({"name": "short", "route": [[0,0],[0,5],[-2,6.5]], "seed": 4})";
        const auto sim = test::run_command(
            kExe + " sim --scene " + dir_->file("route.json") + " --out " + dir_->file("walk"), true);
        ASSERT_EQ(sim.exit_code, 0) << sim.out;
        record_ = new test::CommandResult(test::run_command(
            kExe + " record --camera " + dir_->file("walk/record/camera.yaml") + " --images " +
                dir_->file("walk/record") + " --map-out " + dir_->file("route.map") + " --sequential",
            true));
    }
    static void TearDownTestSuite() {
        delete record_;
        delete dir_;
    }
    static std::string verify(const std::string& map) {
        return kExe + " verify --camera " + dir_->file("walk/navigate/camera.yaml") + " --map " + map +
               " --images " + dir_->file("walk/navigate");
    }
    static test::TempDir* dir_;
    static test::CommandResult* record_;
};
test::TempDir* CliRecordVerify::dir_ = nullptr;
test::CommandResult* CliRecordVerify::record_ = nullptr;

TEST_F(CliRecordVerify, RecordWritesAMapAndSaysWhatItDid) {
    ASSERT_EQ(record_->exit_code, 0) << record_->out;
    const auto j = nlohmann::json::parse(test::last_line(record_->out));
    for (const char* key :
         {"frames", "tracked", "keyframes", "map_points", "loops", "seconds", "fps", "map_bytes"}) {
        EXPECT_TRUE(j.contains(key)) << key;
    }
    EXPECT_GE(j.at("tracked").get<double>(), 0.95 * j.at("frames").get<double>());
    EXPECT_EQ(j.at("map_bytes").get<std::uintmax_t>(), std::filesystem::file_size(dir_->file("route.map")));
    EXPECT_NE(record_->out.find("100%"), std::string::npos) << "no progress shown";
}

TEST_F(CliRecordVerify, VerifyLocalizesTheNavigateWalkAndCallsTheMapUsable) {
    ASSERT_EQ(record_->exit_code, 0);
    const auto r = test::run_command(verify(dir_->file("route.map")), true);
    ASSERT_EQ(r.exit_code, 0) << r.out;
    const auto j = nlohmann::json::parse(test::last_line(r.out));
    const double frames = j.at("frames").get<double>();
    EXPECT_GE(j.at("localized").get<double>(), 0.95 * frames);
    EXPECT_EQ(
        j.at("localized").get<double>() + j.at("low_confidence").get<double>() + j.at("lost").get<double>(),
        frames);
    EXPECT_LE(j.at("first_fix_s").get<double>(), 1.0);
    EXPECT_GE(j.at("route_coverage").get<double>(), 0.9);
    EXPECT_TRUE(j.at("usable").get<bool>());
    EXPECT_NE(r.out.find("the map is usable"), std::string::npos) << r.out;
    // The floor and the scale's drift along the route are part of the verdict, and said.
    EXPECT_NE(r.out.find("floor found under"), std::string::npos) << r.out;
    EXPECT_GT(j.at("scale_spread").get<double>(), 0.0);
    EXPECT_LT(j.at("scale_spread").get<double>(), 0.04);
}

TEST_F(CliRecordVerify, ACorruptMapIsRefusedWithAClearError) {
    ASSERT_EQ(record_->exit_code, 0);
    const std::string bad = dir_->file("corrupt.map");
    std::filesystem::copy_file(dir_->file("route.map"), bad,
                               std::filesystem::copy_options::overwrite_existing);
    {
        std::fstream f(bad, std::ios::in | std::ios::out | std::ios::binary);
        f.seekp(1000);
        f.put('\x5a');
    }
    const auto r = test::run_command(verify(bad), true);
    EXPECT_EQ(r.exit_code, 1) << r.out;
    EXPECT_NE(r.out.find("checksum"), std::string::npos) << r.out;
    std::filesystem::resize_file(bad, 100);
    const auto t = test::run_command(verify(bad), true);
    EXPECT_EQ(t.exit_code, 1) << t.out;
    EXPECT_NE(t.out.find("truncated"), std::string::npos) << t.out;
}

TEST_F(CliRecordVerify, ARecordingThatNeverInitializesKeepsTheOldMap) {
    ASSERT_EQ(record_->exit_code, 0);
    // Two frames cannot make a map: the command fails and the good map stays as it was.
    std::filesystem::create_directories(dir_->path() / "two");
    for (const char* name : {"000000.png", "000001.png"}) {
        std::filesystem::copy_file(dir_->path() / "walk/record/rgb" / name, dir_->path() / "two" / name);
    }
    const std::string before = test::read_file(dir_->file("route.map"));
    const auto r =
        test::run_command(kExe + " record --camera " + dir_->file("walk/record/camera.yaml") + " --images " +
                              dir_->file("two") + " --fps 30 --map-out " + dir_->file("route.map"),
                          true);
    EXPECT_NE(r.exit_code, 0);
    EXPECT_NE(r.out.find("never initialized"), std::string::npos) << r.out;
    EXPECT_EQ(test::read_file(dir_->file("route.map")), before);
}

TEST_F(CliRecordVerify, RealTimeFeedsFramesNoFasterThanTheCameraWould) {
    ASSERT_EQ(record_->exit_code, 0);
    // 45 frames at 30 fps span 44/30 s: paced as a camera would deliver them, recording cannot take
    // less (unpaced, tracking takes them as fast as it can: 1.2 s on the 810-frame bench walk).
    std::filesystem::create_directories(dir_->path() / "paced");
    for (int i = 0; i < 45; ++i) {
        char name[16];
        std::snprintf(name, sizeof name, "%06d.png", i);
        std::filesystem::copy_file(dir_->path() / "walk/record/rgb" / name, dir_->path() / "paced" / name);
    }
    const auto r =
        test::run_command(kExe + " record --real-time --camera " + dir_->file("walk/record/camera.yaml") +
                              " --images " + dir_->file("paced") + " --fps 30",
                          true);
    ASSERT_EQ(r.exit_code, 0) << r.out;
    const auto j = nlohmann::json::parse(test::last_line(r.out));
    EXPECT_EQ(j.at("frames").get<int>(), 45);
    EXPECT_GE(j.at("seconds").get<double>(), 44.0 / 30.0);
}

// `blindnav scale` with check points: the scale is stored in the map, navigate uses it and says so;
// a wrong value is refused and writes nothing.
TEST_F(CliRecordVerify, CheckPointsScaleTheMapAndNavigateUsesThem) {
    ASSERT_EQ(record_->exit_code, 0);
    // The tape measure: the true distance between the camera positions at 0.5 s and 4.0 s.
    std::map<long, Eigen::Vector3d> truth;
    std::istringstream gt(test::read_file(dir_->file("walk/record/groundtruth.txt")));
    for (std::string line; std::getline(gt, line);) {
        if (line.empty() || line[0] == '#')
            continue;
        std::istringstream l(line);
        double t, x, y, z;
        l >> t >> x >> y >> z;
        truth[std::lround(t * 1000)] = Eigen::Vector3d(x, y, z);
    }
    ASSERT_TRUE(truth.count(500) && truth.count(4000));
    const double measured = (truth[500] - truth[4000]).norm();
    const auto r = test::run_command(kExe + " scale --map " + dir_->file("route.map") + " --out " +
                                         dir_->file("scaled.map") + " --check-points 0.5 4.0 " +
                                         std::to_string(measured),
                                     true);
    ASSERT_EQ(r.exit_code, 0) << r.out;
    const auto j = nlohmann::json::parse(test::last_line(r.out));
    EXPECT_EQ(j.at("source"), "check_points");
    // The keyframes nearest those times are up to a few frames off them: within 5 % of the eye height's.
    EXPECT_LT(std::abs(j.at("differs_percent").get<double>()), 5.0) << r.out;
    const auto nav =
        test::run_command(kExe + " navigate --camera " + dir_->file("walk/navigate/camera.yaml") + " --map " +
                              dir_->file("scaled.map") + " --images " + dir_->file("walk/navigate"),
                          true);
    ASSERT_EQ(nav.exit_code, 0) << nav.out;
    EXPECT_NE(nav.out.find("(check points at 0.5 s and 4 s"), std::string::npos) << nav.out;

    const auto bad = test::run_command(kExe + " scale --map " + dir_->file("route.map") + " --out " +
                                           dir_->file("bad.map") + " --metres-per-unit 0",
                                       true);
    EXPECT_EQ(bad.exit_code, 1) << bad.out;
    EXPECT_NE(bad.out.find("metres per map unit"), std::string::npos) << bad.out;
    EXPECT_FALSE(std::filesystem::exists(dir_->file("bad.map")));
    const auto cleared =
        test::run_command(kExe + " scale --map " + dir_->file("scaled.map") + " --clear", true);
    ASSERT_EQ(cleared.exit_code, 0) << cleared.out;
    EXPECT_TRUE(nlohmann::json::parse(test::last_line(cleared.out)).at("metres_per_unit").is_null());
    // Without the scale section, the map is byte for byte the recorded one again.
    EXPECT_EQ(test::read_file(dir_->file("scaled.map")), test::read_file(dir_->file("route.map")));
}

TEST_F(CliRecordVerify, AMissingCameraFileIsNamed) {
    const auto r = test::run_command(kExe + " verify --camera /nonexistent/cam.yaml --map " +
                                         dir_->file("route.map") + " --images " + dir_->file("walk/navigate"),
                                     true);
    EXPECT_EQ(r.exit_code, 1);
    EXPECT_NE(r.out.find("/nonexistent/cam.yaml"), std::string::npos) << r.out;
}

}  // namespace
}  // namespace blindnav
