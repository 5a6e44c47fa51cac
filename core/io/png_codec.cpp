#include "core/io/png_codec.hpp"

#include <cerrno>
#include <csetjmp>
#include <cstdio>
#include <cstring>
#include <memory>
#include <vector>

#include <png.h>

#include "core/common/error.hpp"

namespace blindnav::io {
namespace {

// libpng reports errors through a callback that must not return: it longjmps back to the setjmp
// in the calling function. The functions that call setjmp hold no C++ object whose destructor a
// longjmp would skip; the message is copied here and thrown after the jump.
struct PngErrorSink {
    char message[256] = "";
};

void on_png_error(png_structp png, png_const_charp message) {
    auto* sink = static_cast<PngErrorSink*>(png_get_error_ptr(png));
    std::snprintf(sink->message, sizeof sink->message, "%s", message);
    png_longjmp(png, 1);
}

void on_png_warning(png_structp, png_const_charp) {}  // e.g. a bad ancillary chunk: the pixels are fine

struct FileCloser {
    void operator()(std::FILE* f) const { std::fclose(f); }
};
using File = std::unique_ptr<std::FILE, FileCloser>;

struct PngLayout {
    png_uint_32 width = 0, height = 0;
    int channels = 0, bit_depth = 0;
};

struct MemoryReader {
    const std::uint8_t* data;
    std::size_t size, at;
};

void read_from_memory(png_structp png, png_bytep out, png_size_t length) {
    auto* reader = static_cast<MemoryReader*>(png_get_io_ptr(png));
    if (length > reader->size - reader->at)
        png_error(png, "the file ends early (truncated)");
    std::memcpy(out, reader->data + reader->at, length);
    reader->at += length;
}

// Reads the header and sets up the transforms; false with sink.message on a libpng error.
bool read_header(png_structp png, png_infop info, MemoryReader* reader, PngLayout* layout) {
    if (setjmp(png_jmpbuf(png)))
        return false;
    png_set_read_fn(png, reader, read_from_memory);
    png_read_info(png, info);
    const int colour = png_get_color_type(png, info);
    const int depth = png_get_bit_depth(png, info);
    if (colour == PNG_COLOR_TYPE_PALETTE)
        png_set_palette_to_rgb(png);
    if (colour == PNG_COLOR_TYPE_GRAY && depth < 8)
        png_set_expand_gray_1_2_4_to_8(png);
    // Alpha dropped, not composed, as imread does (a palette's transparency, which expanding the
    // palette turns into alpha, included).
    png_set_strip_alpha(png);
    if (depth == 16)
        png_set_swap(png);  // PNG stores big-endian samples
    png_set_bgr(png);
    png_set_interlace_handling(png);
    png_read_update_info(png, info);
    layout->width = png_get_image_width(png, info);
    layout->height = png_get_image_height(png, info);
    layout->channels = png_get_channels(png, info);
    layout->bit_depth = png_get_bit_depth(png, info);
    return true;
}

bool read_rows(png_structp png, png_infop info, png_bytepp rows) {
    if (setjmp(png_jmpbuf(png)))
        return false;
    png_read_image(png, rows);
    png_read_end(png, info);
    return true;
}

bool write_rows(png_structp png, png_infop info, std::FILE* file, const PngLayout& layout, int compression,
                png_bytepp rows) {
    if (setjmp(png_jmpbuf(png)))
        return false;
    png_init_io(png, file);
    png_set_compression_level(png, compression);
    // Sub filtering only, zlib's default strategy: a rendered route at level 1 writes as fast as
    // with OpenCV's writer, 3 % larger (run-length strategy: 20 % larger).
    png_set_filter(png, PNG_FILTER_TYPE_BASE, PNG_FILTER_SUB);
    const int colour = layout.channels == 1   ? PNG_COLOR_TYPE_GRAY
                       : layout.channels == 3 ? PNG_COLOR_TYPE_RGB
                                              : PNG_COLOR_TYPE_RGB_ALPHA;
    png_set_IHDR(png, info, layout.width, layout.height, layout.bit_depth, colour, PNG_INTERLACE_NONE,
                 PNG_COMPRESSION_TYPE_BASE, PNG_FILTER_TYPE_BASE);
    png_write_info(png, info);
    if (layout.channels >= 3)
        png_set_bgr(png);
    if (layout.bit_depth == 16)
        png_set_swap(png);
    png_write_image(png, rows);
    png_write_end(png, info);
    return true;
}

std::vector<png_bytep> row_pointers(const cv::Mat& image) {
    std::vector<png_bytep> rows(static_cast<std::size_t>(image.rows));
    for (int y = 0; y < image.rows; ++y)
        rows[static_cast<std::size_t>(y)] = const_cast<png_bytep>(image.ptr<png_byte>(y));
    return rows;
}

}  // namespace

cv::Mat decode_png(const std::uint8_t* data, std::size_t bytes, const std::string& path) {
    MemoryReader reader{data, bytes, 0};
    PngErrorSink sink;
    png_structp png = png_create_read_struct(PNG_LIBPNG_VER_STRING, &sink, on_png_error, on_png_warning);
    png_infop info = png ? png_create_info_struct(png) : nullptr;
    if (info == nullptr) {
        png_destroy_read_struct(&png, nullptr, nullptr);
        throw Error(path + ": out of memory reading a PNG");
    }
    struct Destroy {
        png_structp& png;
        png_infop& info;
        ~Destroy() { png_destroy_read_struct(&png, &info, nullptr); }
    } destroy{png, info};
    PngLayout layout;
    if (!read_header(png, info, &reader, &layout))
        throw Error(path + ": not a readable PNG: " + sink.message);
    // Bounded before allocating: a header may claim anything (libpng's own limit is 1e6 x 1e6).
    constexpr png_uint_32 kMaxSide = 1 << 15;
    if (layout.width == 0 || layout.height == 0 || layout.width > kMaxSide || layout.height > kMaxSide ||
        (layout.channels != 1 && layout.channels != 3) || (layout.bit_depth != 8 && layout.bit_depth != 16))
        throw Error(path + ": PNG of " + std::to_string(layout.width) + "x" + std::to_string(layout.height) +
                    " with " + std::to_string(layout.channels) + " channels of " +
                    std::to_string(layout.bit_depth) + " bits is not supported");
    cv::Mat image(static_cast<int>(layout.height), static_cast<int>(layout.width),
                  CV_MAKETYPE(layout.bit_depth == 16 ? CV_16U : CV_8U, layout.channels));
    std::vector<png_bytep> rows = row_pointers(image);
    if (!read_rows(png, info, rows.data()))
        throw Error(path + ": PNG data is corrupt: " + sink.message);
    return image;
}

void write_png(const std::string& path, const cv::Mat& image, int compression) {
    const int channels = image.channels();
    if (image.empty() || (image.depth() != CV_8U && image.depth() != CV_16U) ||
        (channels != 1 && channels != 3 && channels != 4))
        throw Error(path + ": only 8- or 16-bit grey, BGR or BGRA images are written as PNG");
    const PngLayout layout{static_cast<png_uint_32>(image.cols), static_cast<png_uint_32>(image.rows),
                           channels, image.depth() == CV_16U ? 16 : 8};
    File file(std::fopen(path.c_str(), "wb"));
    if (!file)
        throw Error(path + ": cannot create: " + std::strerror(errno));
    PngErrorSink sink;
    png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, &sink, on_png_error, on_png_warning);
    png_infop info = png ? png_create_info_struct(png) : nullptr;
    if (info == nullptr) {
        png_destroy_write_struct(&png, nullptr);
        throw Error(path + ": out of memory writing a PNG");
    }
    struct Destroy {
        png_structp& png;
        png_infop& info;
        ~Destroy() { png_destroy_write_struct(&png, &info); }
    } destroy{png, info};
    std::vector<png_bytep> rows = row_pointers(image);
    if (!write_rows(png, info, file.get(), layout, compression, rows.data()))
        throw Error(path + ": writing the PNG failed: " + sink.message);
    std::FILE* raw = file.release();
    if (std::ferror(raw) != 0 || std::fclose(raw) != 0)
        throw Error(path + ": writing the PNG failed (disk full?)");
}

}  // namespace blindnav::io
