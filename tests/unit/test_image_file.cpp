// The PNG and JPEG codecs against OpenCV's own imgcodecs, which the product no longer links but
// this test does, as the independent reference: what image_file.hpp reads must be what imread
// would have given, pixel for pixel.

#include "core/io/image_file.hpp"

#include <cstdio>
#include <fstream>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "core/common/error.hpp"
#include "core/io/jpeg_codec.hpp"
#include "core/io/png_codec.hpp"
#include "tests/support/test_support.hpp"

namespace blindnav::io {
namespace {

cv::Mat noise(int rows, int cols, int type, int seed) {
    cv::Mat m(rows, cols, type);
    cv::RNG rng(static_cast<std::uint64_t>(seed));
    rng.fill(m, cv::RNG::UNIFORM, 0, CV_MAT_DEPTH(type) == CV_16U ? 65536 : 256);
    return m;
}

// A camera-like picture: smooth shading and edges, so that JPEG keeps detail to compare.
cv::Mat scene(int rows, int cols) {
    cv::Mat m(rows, cols, CV_8UC3);
    for (int y = 0; y < rows; ++y)
        for (int x = 0; x < cols; ++x)
            m.at<cv::Vec3b>(y, x) = {static_cast<uchar>(x * 3), static_cast<uchar>(y * 2 + (x / 8) % 2 * 60),
                                     static_cast<uchar>((x + y) % 256)};
    return m;
}

bool identical(const cv::Mat& a, const cv::Mat& b) {
    return a.type() == b.type() && a.size() == b.size() && cv::norm(a, b, cv::NORM_INF) == 0;
}

std::vector<std::uint8_t> slurp(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

void spit(const std::string& path, const std::vector<std::uint8_t>& bytes) {
    std::ofstream(path, std::ios::binary)
        .write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
}

TEST(PngFile, ReadsWhatOpenCvWroteAsImreadWould) {
    test::TempDir dir;
    const std::vector<std::pair<const char*, cv::Mat>> cases = {
        {"grey8", noise(37, 53, CV_8UC1, 1)},  {"bgr8", noise(37, 53, CV_8UC3, 2)},
        {"bgra8", noise(37, 53, CV_8UC4, 3)},  {"grey16", noise(37, 53, CV_16UC1, 4)},
        {"bgr16", noise(37, 53, CV_16UC3, 5)},
    };
    for (const auto& [name, image] : cases) {
        const std::string path = dir.file(std::string(name) + ".png");
        ASSERT_TRUE(cv::imwrite(path, image));
        const cv::Mat reference = cv::imread(path, cv::IMREAD_ANYCOLOR | cv::IMREAD_ANYDEPTH);
        const cv::Mat ours = read_image(path);
        EXPECT_TRUE(identical(ours, reference)) << name;
    }
    // A 1-bit PNG (bits widened to 0 / 255) and an interlaced one.
    const std::string bilevel = dir.file("bilevel.png");
    cv::Mat bits = noise(20, 30, CV_8UC1, 6) > 128;
    ASSERT_TRUE(cv::imwrite(bilevel, bits, {cv::IMWRITE_PNG_BILEVEL, 1}));
    EXPECT_TRUE(
        identical(read_image(bilevel), cv::imread(bilevel, cv::IMREAD_ANYCOLOR | cv::IMREAD_ANYDEPTH)));
    EXPECT_TRUE(identical(read_image(bilevel), bits));
}

TEST(PngFile, WritesWhatOpenCvReadsBackExactly) {
    test::TempDir dir;
    for (int type : {CV_8UC1, CV_8UC3, CV_8UC4, CV_16UC1, CV_16UC3}) {
        const cv::Mat image = noise(41, 29, type, type);
        for (int level : {0, 1, 9}) {
            std::string path = dir.file("w");
            path += std::to_string(type * 10 + level);
            path += ".png";
            write_png(path, image, level);
            EXPECT_TRUE(identical(cv::imread(path, cv::IMREAD_UNCHANGED), image))
                << type << " level " << level;
        }
    }
}

TEST(PngFile, ACorruptOrTruncatedFileIsAnErrorNamingIt) {
    test::TempDir dir;
    const std::string good = dir.file("good.png");
    write_png(good, noise(64, 64, CV_8UC3, 7));
    std::vector<std::uint8_t> bytes = slurp(good);
    const std::string truncated = dir.file("truncated.png");
    spit(truncated, {bytes.begin(), bytes.begin() + static_cast<long>(bytes.size() / 2)});
    std::vector<std::uint8_t> flipped = bytes;
    for (std::size_t i = 40; i < flipped.size(); i += 97)
        flipped[i] ^= 0x5A;
    const std::string corrupt = dir.file("corrupt.png");
    spit(corrupt, flipped);
    for (const std::string& path : {truncated, corrupt}) {
        try {
            read_image(path);
            ADD_FAILURE() << path << " was read";
        } catch (const Error& e) {
            EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
        }
    }
    EXPECT_THROW(read_image(dir.file("absent.png")), Error);
    EXPECT_THROW(write_png(dir.file("no/such/dir.png"), noise(4, 4, CV_8UC1, 1)), Error);
    EXPECT_THROW(write_png(dir.file("float.png"), cv::Mat(4, 4, CV_32FC1)), Error);
}

TEST(JpegFile, DecodesAsOpenCvDoesInEveryMode) {
    std::vector<std::uint8_t> colour, grey;
    ASSERT_TRUE(cv::imencode(".jpg", scene(120, 160), colour));
    cv::Mat grey_scene;
    cv::extractChannel(scene(120, 160), grey_scene, 1);
    ASSERT_TRUE(cv::imencode(".jpg", grey_scene, grey));
    struct Case {
        const std::vector<std::uint8_t>* bytes;
        JpegOutput ours;
        int opencv;
    };
    for (const Case& c : {Case{&colour, JpegOutput::as_stored, cv::IMREAD_ANYCOLOR},
                          Case{&colour, JpegOutput::grey, cv::IMREAD_GRAYSCALE},
                          Case{&colour, JpegOutput::bgr, cv::IMREAD_COLOR},
                          Case{&grey, JpegOutput::as_stored, cv::IMREAD_ANYCOLOR},
                          Case{&grey, JpegOutput::bgr, cv::IMREAD_COLOR}}) {
        std::string why = "unset";
        const std::optional<cv::Mat> ours = decode_jpeg(c.bytes->data(), c.bytes->size(), c.ours, &why);
        ASSERT_TRUE(ours.has_value()) << why;
        EXPECT_TRUE(why.empty()) << why;
        const cv::Mat reference = cv::imdecode(*c.bytes, c.opencv);
        EXPECT_TRUE(identical(*ours, reference)) << "mode " << c.opencv;
    }
}

// An APP1 "Exif" segment with one IFD entry, orientation = `value`, inserted after SOI.
std::vector<std::uint8_t> with_orientation(const std::vector<std::uint8_t>& jpeg, int value) {
    static constexpr std::uint8_t kApp1[] = {
        0xFF, 0xE1, 0,   34,                // APP1, length 34 (itself included)
        'E',  'x',  'i', 'f', 0, 0,         // the Exif header
        'I',  'I',  42,  0,   8, 0, 0, 0,   // TIFF, little-endian, IFD at 8
        1,    0,                            // one entry
        0x12, 0x01, 3,   0,   1, 0, 0, 0,   // orientation, SHORT, count 1
        0,    0,    0,   0,   0, 0, 0, 0};  // its value (set below), then no next IFD
    std::vector<std::uint8_t> out;
    out.reserve(jpeg.size() + sizeof kApp1);
    out.push_back(jpeg[0]);
    out.push_back(jpeg[1]);
    for (std::uint8_t b : kApp1)
        out.push_back(b);
    out[2 + 4 + 6 + 8 + 2 + 8] = static_cast<std::uint8_t>(value);
    for (std::size_t i = 2; i < jpeg.size(); ++i)
        out.push_back(jpeg[i]);
    return out;
}

TEST(JpegFile, IsTurnedUprightByItsExifOrientationAsImreadDoes) {
    test::TempDir dir;
    std::vector<std::uint8_t> plain;
    ASSERT_TRUE(cv::imencode(".jpg", scene(60, 90), plain));
    for (int orientation = 1; orientation <= 8; ++orientation) {
        std::string path = dir.file("o");
        path += std::to_string(orientation);
        path += ".jpg";
        spit(path, with_orientation(plain, orientation));
        const cv::Mat reference = cv::imread(path, cv::IMREAD_ANYCOLOR);
        const cv::Mat ours = read_image(path);
        EXPECT_TRUE(identical(ours, reference)) << "orientation " << orientation;
        EXPECT_EQ(ours.cols, orientation >= 5 ? 60 : 90) << "orientation " << orientation;
    }
}

TEST(JpegFile, DamagedDataIsSaidAndNotAJpegIsRefused) {
    std::vector<std::uint8_t> bytes;
    ASSERT_TRUE(cv::imencode(".jpg", scene(120, 160), bytes));
    std::string why;
    const std::vector<std::uint8_t> cut(bytes.begin(), bytes.begin() + static_cast<long>(bytes.size() / 2));
    const std::optional<cv::Mat> partial = decode_jpeg(cut.data(), cut.size(), JpegOutput::grey, &why);
    ASSERT_TRUE(partial.has_value());  // libjpeg fills in the rest, as a camera's torn frame would be
    EXPECT_FALSE(why.empty());
    const std::vector<std::uint8_t> junk = {0xFF, 0xD8, 0x00, 0x11, 0x22, 0x33, 0x44};
    EXPECT_FALSE(decode_jpeg(junk.data(), junk.size(), JpegOutput::grey, &why).has_value());
    EXPECT_FALSE(why.empty());
    EXPECT_FALSE(decode_jpeg(bytes.data() + 2, bytes.size() - 2, JpegOutput::grey, &why).has_value());
    // As a file: the error names it and says what libjpeg found.
    test::TempDir dir;
    spit(dir.file("junk.jpg"), junk);
    try {
        read_image(dir.file("junk.jpg"));
        ADD_FAILURE() << "junk.jpg was read";
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("junk.jpg: not a readable JPEG ("), std::string::npos)
            << e.what();
    }
}

TEST(JpegFile, WritesWhatOpenCvReads) {
    test::TempDir dir;
    const cv::Mat image = scene(48, 64);
    write_image(dir.file("out.jpg"), image);
    const cv::Mat back = cv::imread(dir.file("out.jpg"), cv::IMREAD_COLOR);
    ASSERT_EQ(back.size(), image.size());
    // Lossy at quality 95: close, not equal.
    EXPECT_LT(cv::norm(back, image, cv::NORM_L1) / static_cast<double>(image.total() * 3), 3.0);
}

TEST(ImageFile, ColourIsReadAsImreadColourReadsIt) {
    test::TempDir dir;
    std::vector<std::uint8_t> grey_jpeg;
    cv::Mat grey_scene;
    cv::extractChannel(scene(40, 60), grey_scene, 0);
    ASSERT_TRUE(cv::imencode(".jpg", grey_scene, grey_jpeg));
    spit(dir.file("grey.jpg"), grey_jpeg);
    ASSERT_TRUE(cv::imwrite(dir.file("grey.png"), noise(20, 30, CV_8UC1, 11)));
    ASSERT_TRUE(cv::imwrite(dir.file("bgr.png"), noise(20, 30, CV_8UC3, 12)));
    for (const char* name : {"grey.jpg", "grey.png", "bgr.png"}) {
        const cv::Mat ours = read_colour_image(dir.file(name));
        EXPECT_TRUE(identical(ours, cv::imread(dir.file(name), cv::IMREAD_COLOR))) << name;
        EXPECT_EQ(ours.type(), CV_8UC3) << name;
    }
}

TEST(ImageFile, OtherFormatsGoThroughOpenCvsCodecs) {
    test::TempDir dir;
    const cv::Mat image = noise(16, 24, CV_8UC3, 9);
    write_image(dir.file("x.bmp"), image);  // through the plugin
    EXPECT_TRUE(identical(cv::imread(dir.file("x.bmp"), cv::IMREAD_COLOR), image));
    EXPECT_TRUE(identical(read_image(dir.file("x.bmp")), image));
    spit(dir.file("junk.png"), {1, 2, 3, 4, 5});
    EXPECT_THROW(read_image(dir.file("junk.png")), Error);
    spit(dir.file("empty.png"), {});
    EXPECT_THROW(read_image(dir.file("empty.png")), Error);
}

}  // namespace
}  // namespace blindnav::io
