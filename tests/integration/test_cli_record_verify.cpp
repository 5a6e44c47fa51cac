// `blindnav record` then `blindnav verify`, as a helper runs them: a short synthetic route is mapped,
// the map file is written, the navigate walk is verified in it; bad inputs give clear errors and
// never replace a good map.
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>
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

TEST_F(CliRecordVerify, AMissingCameraFileIsNamed) {
    const auto r = test::run_command(kExe + " verify --camera /nonexistent/cam.yaml --map " +
                                         dir_->file("route.map") + " --images " + dir_->file("walk/navigate"),
                                     true);
    EXPECT_EQ(r.exit_code, 1);
    EXPECT_NE(r.out.find("/nonexistent/cam.yaml"), std::string::npos) << r.out;
}

}  // namespace
}  // namespace blindnav
