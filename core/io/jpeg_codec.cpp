#include "core/io/jpeg_codec.hpp"

#include <csetjmp>
#include <cstdio>
#include <cstring>
#include <vector>

#include <jerror.h>
#include <jpeglib.h>
#include <opencv2/core.hpp>

#include "core/common/error.hpp"

namespace blindnav::io {
namespace {

// libjpeg's error handler must not return: it longjmps back to the function that called setjmp,
// which holds no C++ object whose destructor the jump would skip. The message is kept here.
struct JpegErrors {
    jpeg_error_mgr manager{};
    std::jmp_buf jump{};
    char message[JMSG_LENGTH_MAX] = "";
    int warnings = 0;
};

void on_jpeg_error(j_common_ptr info) {
    auto* errors = reinterpret_cast<JpegErrors*>(info->err);
    (*info->err->format_message)(info, errors->message);
    std::longjmp(errors->jump, 1);
}

void on_jpeg_message(j_common_ptr info, int level) {
    if (level < 0)  // a warning: corrupt or truncated data that libjpeg decodes anyway
        ++reinterpret_cast<JpegErrors*>(info->err)->warnings;
}

// The error manager for a compress or decompress struct: errors jump, warnings are counted.
jpeg_error_mgr* error_manager(JpegErrors* errors) {
    jpeg_error_mgr* manager = jpeg_std_error(&errors->manager);
    manager->error_exit = on_jpeg_error;
    manager->emit_message = on_jpeg_message;
    return manager;
}

struct JpegLayout {
    int width = 0, height = 0, channels = 0;
    int orientation = 1;  // EXIF: 1 upright ... 8
};

// EXIF orientation from an APP1 marker ("Exif\0\0" + a TIFF header), 1 when absent or unreadable.
int exif_orientation(const jpeg_saved_marker_ptr markers) {
    for (jpeg_saved_marker_ptr m = markers; m != nullptr; m = m->next) {
        const JOCTET* d = m->data;
        const unsigned n = m->data_length;
        if (m->marker != JPEG_APP0 + 1 || n < 14 || std::memcmp(d, "Exif\0\0", 6) != 0)
            continue;
        const JOCTET* tiff = d + 6;
        const unsigned size = n - 6;
        const bool little = tiff[0] == 'I';
        auto u16 = [&](unsigned at) {
            return little ? tiff[at] | tiff[at + 1] << 8 : tiff[at] << 8 | tiff[at + 1];
        };
        auto u32 = [&](unsigned at) {
            return little ? static_cast<unsigned>(u16(at) | u16(at + 2) << 16)
                          : static_cast<unsigned>(u16(at) << 16 | u16(at + 2));
        };
        const unsigned ifd = u32(4);
        if (ifd > size - 2)
            return 1;
        const unsigned entries = static_cast<unsigned>(u16(ifd));
        for (unsigned e = 0; e < entries; ++e) {
            const unsigned at = ifd + 2 + 12 * e;
            if (at + 12 > size)
                return 1;
            if (u16(at) == 0x0112) {
                const int value = u16(at + 8);
                return value >= 1 && value <= 8 ? value : 1;
            }
        }
    }
    return 1;
}

bool read_header(jpeg_decompress_struct* info, JpegErrors* errors, const std::uint8_t* data,
                 std::size_t bytes, JpegOutput output, JpegLayout* layout) {
    if (setjmp(errors->jump))
        return false;
    jpeg_mem_src(info, data, static_cast<unsigned long>(bytes));
    jpeg_save_markers(info, JPEG_APP0 + 1, 0xFFFF);
    jpeg_read_header(info, TRUE);
    const bool grey_file = info->jpeg_color_space == JCS_GRAYSCALE;
    if (info->jpeg_color_space != JCS_GRAYSCALE && info->jpeg_color_space != JCS_YCbCr &&
        info->jpeg_color_space != JCS_RGB) {
        std::snprintf(errors->message, sizeof errors->message, "a JPEG in colour space %d (CMYK?)",
                      static_cast<int>(info->jpeg_color_space));
        return false;
    }
    const bool grey = output == JpegOutput::grey || (output == JpegOutput::as_stored && grey_file);
    info->out_color_space = grey ? JCS_GRAYSCALE : JCS_EXT_BGR;
    jpeg_calc_output_dimensions(info);
    layout->width = static_cast<int>(info->output_width);
    layout->height = static_cast<int>(info->output_height);
    layout->channels = grey ? 1 : 3;
    layout->orientation = exif_orientation(info->marker_list);
    return true;
}

bool read_rows(jpeg_decompress_struct* info, JpegErrors* errors, cv::Mat* image) {
    if (setjmp(errors->jump))
        return false;
    jpeg_start_decompress(info);
    while (info->output_scanline < info->output_height) {
        JSAMPROW row = image->ptr<JSAMPLE>(static_cast<int>(info->output_scanline));
        jpeg_read_scanlines(info, &row, 1);
    }
    jpeg_finish_decompress(info);
    return true;
}

// EXIF orientation to upright, as imread does.
cv::Mat upright(const cv::Mat& image, int orientation) {
    if (orientation == 1)
        return image;
    cv::Mat out;
    if (orientation == 2 || orientation == 3 || orientation == 4) {
        cv::flip(image, out, orientation == 2 ? 1 : orientation == 3 ? -1 : 0);
        return out;
    }
    cv::transpose(image, out);
    if (orientation == 6)
        cv::flip(out, out, 1);
    else if (orientation == 7)
        cv::flip(out, out, -1);
    else if (orientation == 8)
        cv::flip(out, out, 0);
    return out;
}

bool write_rows(jpeg_compress_struct* info, JpegErrors* errors, std::FILE* file, const cv::Mat& image,
                int quality) {
    if (setjmp(errors->jump))
        return false;
    jpeg_stdio_dest(info, file);
    info->image_width = static_cast<JDIMENSION>(image.cols);
    info->image_height = static_cast<JDIMENSION>(image.rows);
    info->input_components = image.channels();
    info->in_color_space = image.channels() == 1 ? JCS_GRAYSCALE : JCS_EXT_BGR;
    jpeg_set_defaults(info);
    jpeg_set_quality(info, quality, TRUE);
    jpeg_start_compress(info, TRUE);
    while (info->next_scanline < info->image_height) {
        JSAMPROW row = const_cast<JSAMPROW>(image.ptr<JSAMPLE>(static_cast<int>(info->next_scanline)));
        jpeg_write_scanlines(info, &row, 1);
    }
    jpeg_finish_compress(info);
    return true;
}

}  // namespace

std::optional<cv::Mat> decode_jpeg(const std::uint8_t* data, std::size_t bytes, JpegOutput output,
                                   std::string* why) {
    if (bytes < 4 || data[0] != 0xFF || data[1] != 0xD8) {
        *why = "not a JPEG";
        return std::nullopt;
    }
    JpegErrors errors;
    jpeg_decompress_struct info{};
    info.err = error_manager(&errors);
    jpeg_create_decompress(&info);
    struct Destroy {
        jpeg_decompress_struct& info;
        ~Destroy() { jpeg_destroy_decompress(&info); }
    } destroy{info};
    JpegLayout layout;
    if (!read_header(&info, &errors, data, bytes, output, &layout)) {
        *why = errors.message;
        return std::nullopt;
    }
    constexpr int kMaxSide = 1 << 15;
    if (layout.width <= 0 || layout.height <= 0 || layout.width > kMaxSide || layout.height > kMaxSide) {
        *why = "a JPEG of " + std::to_string(layout.width) + "x" + std::to_string(layout.height);
        return std::nullopt;
    }
    cv::Mat image(layout.height, layout.width, CV_8UC(layout.channels));
    if (!read_rows(&info, &errors, &image)) {
        *why = errors.message;
        return std::nullopt;
    }
    why->clear();
    if (errors.warnings > 0)
        *why = "corrupt or truncated JPEG data (decoded anyway)";
    return upright(image, layout.orientation);
}

void write_jpeg(const std::string& path, const cv::Mat& image, int quality) {
    if (image.empty() || image.depth() != CV_8U || (image.channels() != 1 && image.channels() != 3))
        throw Error(path + ": only 8-bit grey or BGR images are written as JPEG");
    std::FILE* file = std::fopen(path.c_str(), "wb");
    if (file == nullptr)
        throw Error(path + ": cannot create: " + std::strerror(errno));
    JpegErrors errors;
    jpeg_compress_struct info{};
    info.err = error_manager(&errors);
    jpeg_create_compress(&info);
    const bool written = write_rows(&info, &errors, file, image, quality);
    jpeg_destroy_compress(&info);
    const bool stream_failed = std::ferror(file) != 0;
    const bool closed = std::fclose(file) == 0 && !stream_failed;
    if (!written)
        throw Error(path + ": writing the JPEG failed: " + errors.message);
    if (!closed)
        throw Error(path + ": writing the JPEG failed (disk full?)");
}

}  // namespace blindnav::io
