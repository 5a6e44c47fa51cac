#include "core/io/image_sequence.hpp"

#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include "core/common/error.hpp"
#include "tests/support/test_support.hpp"

namespace fs = std::filesystem;

namespace blindnav::io {
namespace {

// An image whose pixels encode its index, so order can be checked after decoding.
cv::Mat numbered_image(int i, int type = CV_8UC3) {
    cv::Mat m(48, 64, type, cv::Scalar::all(10 + 20 * i));
    return m;
}

int decoded_index(const cv::Mat& grey) {
    return static_cast<int>(std::lround((grey.at<uchar>(10, 10) - 10) / 20.0));
}

void write_images(const fs::path& dir, int n, const std::string& ext = ".png") {
    fs::create_directories(dir);
    for (int i = 0; i < n; ++i) {
        char name[32];
        std::snprintf(name, sizeof name, "%06d", i);
        cv::imwrite((dir / (name + ext)).string(), numbered_image(i));
    }
}

void expect_sequence(ImageSequence& seq, const std::vector<double>& times, double tol = 1e-9) {
    ASSERT_EQ(seq.size(), times.size());
    for (std::size_t i = 0; i < times.size(); ++i) {
        auto img = seq.next();
        ASSERT_TRUE(img.has_value()) << i;
        EXPECT_NEAR(img->t, times[i], tol);
        EXPECT_EQ(img->grey.type(), CV_8UC1);
        EXPECT_EQ(decoded_index(img->grey), static_cast<int>(i));
    }
    EXPECT_FALSE(seq.next().has_value());
}

TEST(ImageSequence, TumFolder) {
    test::TempDir dir;
    write_images(dir.path() / "rgb", 4);
    std::ofstream(dir.file("rgb.txt"))
        << "# color images\n# timestamp filename\n"
        << "1305031102.175304 rgb/000000.png\n1305031102.211214 rgb/000001.png\n"
        << "1305031102.243211 rgb/000002.png\n1305031102.275326 rgb/000003.png\n";
    auto seq = open_image_sequence(dir.path().string());
    EXPECT_EQ(seq->layout(), SequenceLayout::tum);
    expect_sequence(*seq, {1305031102.175304, 1305031102.211214, 1305031102.243211, 1305031102.275326});
}

TEST(ImageSequence, KittiFolder) {
    test::TempDir dir;
    write_images(dir.path() / "image_0", 3);
    std::ofstream(dir.file("times.txt")) << "0.000000e+00\n1.038752e-01\n2.078941e-01\n";
    auto seq = open_image_sequence(dir.path().string());
    EXPECT_EQ(seq->layout(), SequenceLayout::kitti);
    expect_sequence(*seq, {0.0, 0.1038752, 0.2078941});
}

TEST(ImageSequence, KittiCountMismatchIsAnError) {
    test::TempDir dir;
    write_images(dir.path() / "image_0", 3);
    std::ofstream(dir.file("times.txt")) << "0.0\n0.1\n";
    EXPECT_THROW(open_image_sequence(dir.path().string()), Error);
}

TEST(ImageSequence, EurocFolder) {
    test::TempDir dir;
    const fs::path cam = dir.path() / "mav0" / "cam0";
    fs::create_directories(cam / "data");
    std::ofstream csv(cam / "data.csv");
    csv << "#timestamp [ns],filename\n";
    const long long stamps[3] = {1403636579763555584LL, 1403636579813555456LL, 1403636579863555584LL};
    for (int i = 0; i < 3; ++i) {
        cv::imwrite((cam / "data" / (std::to_string(stamps[i]) + ".png")).string(), numbered_image(i));
        csv << stamps[i] << "," << stamps[i] << ".png\n";
    }
    csv.close();
    auto seq = open_image_sequence(dir.path().string());
    EXPECT_EQ(seq->layout(), SequenceLayout::euroc);
    // A double holds epoch seconds to about 0.24 us.
    expect_sequence(*seq, {1403636579.763555584, 1403636579.813555456, 1403636579.863555584}, 3e-7);
}

TEST(ImageSequence, PlainFolderNeedsFps) {
    test::TempDir dir;
    write_images(dir.path(), 3, ".jpg");
    EXPECT_THROW(open_image_sequence(dir.path().string()), Error);
    auto seq = open_image_sequence(dir.path().string(), {.fps = 20});
    EXPECT_EQ(seq->layout(), SequenceLayout::image_folder);
    expect_sequence(*seq, {0.0, 0.05, 0.1});
}

TEST(ImageSequence, VideoFile) {
    test::TempDir dir;
    const std::string path = dir.file("walk.avi");
    {
        cv::VideoWriter writer(path, cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), 10.0, {64, 48}, true);
        ASSERT_TRUE(writer.isOpened());
        for (int i = 0; i < 5; ++i)
            writer.write(numbered_image(i));
    }
    auto seq = open_image_sequence(path);
    EXPECT_EQ(seq->layout(), SequenceLayout::video);
    for (int i = 0; i < 5; ++i) {
        auto img = seq->next();
        ASSERT_TRUE(img.has_value()) << i;
        EXPECT_NEAR(img->t, i * 0.1, 1e-6);
        EXPECT_EQ(img->grey.type(), CV_8UC1);
        EXPECT_NEAR(img->grey.at<uchar>(10, 10), 10 + 20 * i, 3);  // MJPEG is lossy
    }
    EXPECT_FALSE(seq->next().has_value());
}

// The grey image a folder gives is the colour image converted by cv::cvtColor, as the synthetic
// routes hand theirs over in memory, and it does not change when the colour is kept too: libpng's
// own grey conversion rounds otherwise on many pixels, and that alone changed a synthetic map.
TEST(ImageSequence, GreyIsConvertedFromColourWithOrWithoutColourKept) {
    test::TempDir dir;
    fs::create_directories(dir.path() / "rgb");
    cv::RNG rng(7);
    cv::Mat colour(48, 64, CV_8UC3), with_alpha(48, 64, CV_8UC4), deep(48, 64, CV_16UC1);
    rng.fill(colour, cv::RNG::UNIFORM, 0, 256);
    rng.fill(with_alpha, cv::RNG::UNIFORM, 0, 256);
    rng.fill(deep, cv::RNG::UNIFORM, 0, 65536);
    cv::imwrite(dir.file("rgb/0.png"), colour);
    cv::imwrite(dir.file("rgb/1.png"), with_alpha);
    cv::imwrite(dir.file("rgb/2.png"), deep);
    std::ofstream(dir.file("rgb.txt")) << "0.0 rgb/0.png\n0.1 rgb/1.png\n0.2 rgb/2.png\n";
    cv::Mat grey0, grey1, grey2;
    cv::cvtColor(colour, grey0, cv::COLOR_BGR2GRAY);
    cv::cvtColor(with_alpha, grey1, cv::COLOR_BGRA2GRAY);
    deep.convertTo(grey2, CV_8U, 1.0 / 256);
    const std::vector<cv::Mat> expected = {grey0, grey1, grey2};
    // The case this guards: decoding as grey disagrees with the conversion on random colours.
    ASSERT_GT(cv::norm(cv::imread(dir.file("rgb/0.png"), cv::IMREAD_GRAYSCALE), grey0, cv::NORM_INF), 0);
    for (const bool keep_colour : {false, true}) {
        auto seq = open_image_sequence(dir.path().string(), {.colour = keep_colour});
        for (std::size_t i = 0; i < expected.size(); ++i) {
            auto img = seq->next();
            ASSERT_TRUE(img.has_value()) << i;
            ASSERT_EQ(img->grey.type(), CV_8UC1) << i;
            EXPECT_EQ(cv::norm(img->grey, expected[i], cv::NORM_INF), 0)
                << "image " << i << " colour " << keep_colour;
            // Colour only when asked for and when the image has it.
            EXPECT_EQ(!img->bgr.empty(), keep_colour && i < 2) << i;
            if (!img->bgr.empty()) {
                EXPECT_EQ(img->bgr.type(), CV_8UC3);
            }
        }
    }
}

TEST(ImageSequence, MissingImageIsAnErrorNamingIt) {
    test::TempDir dir;
    write_images(dir.path() / "rgb", 2);
    std::ofstream(dir.file("rgb.txt")) << "0.0 rgb/000000.png\n0.1 rgb/gone.png\n0.2 rgb/000001.png\n";
    auto seq = open_image_sequence(dir.path().string());
    ASSERT_TRUE(seq->next().has_value());
    try {
        seq->next();
        FAIL() << "a missing image was skipped";
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("gone.png"), std::string::npos) << e.what();
    }
}

TEST(ImageSequence, NotASequence) {
    test::TempDir dir;
    EXPECT_THROW(open_image_sequence(dir.file("nothing-here")), Error);
    EXPECT_THROW(open_image_sequence(dir.path().string(), {.fps = 30}), Error);  // empty folder
    std::ofstream(dir.file("rgb.txt")) << "0.0 a.png\n0.0 b.png\n";              // not increasing
    EXPECT_THROW(open_image_sequence(dir.path().string()), Error);
}

TEST(ImageSequence, SharedKittiSequence) {
    const auto path = test::shared_path("data/kitti07_first160");
    if (path.empty())
        GTEST_SKIP() << "shared/data/kitti07_first160 is absent: skipping";
    auto seq = open_image_sequence(path.string());
    EXPECT_EQ(seq->layout(), SequenceLayout::kitti);
    EXPECT_EQ(seq->size(), 160u);
    auto first = seq->next();
    ASSERT_TRUE(first.has_value());
    EXPECT_EQ(first->grey.cols, 1226);
    EXPECT_EQ(first->grey.rows, 370);
    EXPECT_DOUBLE_EQ(first->t, 0.0);
    auto second = seq->next();
    EXPECT_NEAR(second->t, 0.1038752, 1e-9);
}

}  // namespace
}  // namespace blindnav::io
