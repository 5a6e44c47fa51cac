// The product's binaries load neither OpenCV's imgcodecs nor its videoio (nor what those pull in):
// PNG and JPEG are read through libpng and libjpeg-turbo, anything else through a plugin loaded
// when needed (core/io/image_file.hpp says why: 54 MB of resident memory and 218 libraries).

#include <string>

#include <gtest/gtest.h>

#include "tests/support/test_support.hpp"

namespace blindnav {
namespace {

void expect_without_codecs(const std::string& exe) {
    const test::CommandResult ldd = test::run_command("ldd " + exe);
    ASSERT_EQ(ldd.exit_code, 0) << ldd.out;
    ASSERT_NE(ldd.out.find("libopencv_core"), std::string::npos) << ldd.out;  // ldd did list them
    for (const char* heavy : {"libopencv_imgcodecs", "libopencv_videoio", "libgdal", "libgdcm", "libavcodec"})
        EXPECT_EQ(ldd.out.find(heavy), std::string::npos) << exe << " loads " << heavy;
}

TEST(LinkedLibraries, TheToolLoadsNoOpenCvCodecs) {
    expect_without_codecs(BLINDNAV_EXE);
}
TEST(LinkedLibraries, TheDaemonLoadsNoOpenCvCodecs) {
    expect_without_codecs(BLINDNAVD_EXE);
}

}  // namespace
}  // namespace blindnav
