// `blindnav detect` as a user runs it: JSON detections for a photo, a clear error for a model that
// is not there. Skipped with a message without ../shared.
#include <set>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "tests/support/test_support.hpp"

namespace blindnav {
namespace {

const std::string kExe = BLINDNAV_EXE;

TEST(CliDetect, PrintsTheDogBicycleAndCarOfTheSamplePhoto) {
    const auto model = test::shared_path("models/yolox-nano");
    const auto photo = test::shared_path("photos/dog.jpg");
    if (model.empty() || photo.empty())
        GTEST_SKIP() << "../shared models or photos are absent: detect CLI check skipped";
    test::TempDir dir;
    const auto r = test::run_command(kExe + " detect --model " + model.string() + " --image " +
                                     photo.string() + " --out " + dir.file("a.jpg"));
    ASSERT_EQ(r.exit_code, 0) << r.out;
    const auto j = nlohmann::json::parse(test::last_line(r.out));
    std::set<std::string> classes;
    for (const auto& d : j.at("detections"))
        classes.insert(d.at("class").get<std::string>());
    EXPECT_TRUE(classes.count("dog") && classes.count("bicycle") &&
                (classes.count("car") || classes.count("truck")));
    EXPECT_FALSE(test::read_file(dir.file("a.jpg")).empty());
}

TEST(CliDetect, AMissingModelIsNamed) {
    const auto r = test::run_command(kExe + " detect --model no-such-model --image x.jpg", true);
    EXPECT_EQ(r.exit_code, 1);
    EXPECT_NE(r.out.find("no-such-model"), std::string::npos) << r.out;
}

}  // namespace
}  // namespace blindnav
