// The shared COCO detectors on the shared photos, through the manifest (checksums verified), and the
// refusal of a model file whose checksum does not match. Skipped with a message without ../shared.
#include <filesystem>
#include <fstream>
#include <set>

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>

#include "core/common/error.hpp"
#include "core/detect/detector.hpp"
#include "tests/support/test_support.hpp"

namespace blindnav::detect {
namespace {

const std::string kManifest = BLINDNAV_MANIFEST;

std::set<std::string> labels_in(const std::string& model, const std::string& photo) {
    const auto manifest = load_manifest(kManifest);
    Detector detector(find_model(manifest, model), test::shared_path("models/" + model).string());
    const cv::Mat image = cv::imread(test::shared_path("photos/" + photo).string());
    std::set<std::string> labels;
    for (const Detection& d : detector.detect(image)) {
        labels.insert(d.label);
        EXPECT_GE(d.box.x, 0);
        EXPECT_LE(d.box.x + d.box.width, image.cols + 1e-3);
        EXPECT_GT(d.score, 0.3f);
    }
    return labels;
}

class SharedModel : public ::testing::TestWithParam<std::string> {
  protected:
    void SetUp() override {
        if (test::shared_path("models/" + GetParam()).empty() || test::shared_path("photos").empty()) {
            GTEST_SKIP() << "../shared/models/" << GetParam()
                         << " or ../shared/photos is absent: detector check skipped";
        }
    }
};
INSTANTIATE_TEST_SUITE_P(Models, SharedModel, ::testing::Values("yolo-fastest-1.1-xl", "yolox-nano"),
                         [](const auto& info) {
                             return info.param == "yolox-nano" ? std::string("yolox_nano")
                                                               : std::string("yolo_fastest");
                         });

TEST_P(SharedModel, FindsTheDogBicycleAndCar) {
    const auto labels = labels_in(GetParam(), "dog.jpg");
    EXPECT_TRUE(labels.count("dog"));
    EXPECT_TRUE(labels.count("bicycle"));
    EXPECT_TRUE(labels.count("car") || labels.count("truck"));
}

TEST_P(SharedModel, FindsThePersonDogAndHorse) {
    const auto labels = labels_in(GetParam(), "person.jpg");
    EXPECT_TRUE(labels.count("person"));
    EXPECT_TRUE(labels.count("dog"));
    EXPECT_TRUE(labels.count("horse") || labels.count("sheep") || labels.count("cow"));
}

TEST_P(SharedModel, ATamperedFileIsRefused) {
    const auto manifest = load_manifest(kManifest);
    const ModelEntry& entry = find_model(manifest, GetParam());
    test::TempDir dir;
    for (const auto& [role, f] : entry.files) {
        std::filesystem::copy_file(test::shared_path("models/" + GetParam()) / f.name, dir.path() / f.name);
    }
    const std::string names = (dir.path() / entry.files.at("names").name).string();
    std::filesystem::permissions(names, std::filesystem::perms::owner_write,
                                 std::filesystem::perm_options::add);
    { std::ofstream(names, std::ios::app) << "extra\n"; }
    try {
        Detector d(entry, dir.path().string());
        FAIL() << "a tampered model was accepted";
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("checksum"), std::string::npos) << e.what();
    }
}

TEST(Manifest, EveryEntryIsComplete) {
    const auto manifest = load_manifest(kManifest);
    EXPECT_GE(manifest.size(), 2u);
    for (const auto& e : manifest) {
        EXPECT_FALSE(e.url.empty()) << e.name;
        EXPECT_FALSE(e.licence.empty()) << e.name;
    }
    EXPECT_THROW(find_model(manifest, "yolov99"), Error);
}

}  // namespace
}  // namespace blindnav::detect
