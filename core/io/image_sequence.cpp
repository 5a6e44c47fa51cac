#include "core/io/image_sequence.hpp"

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <utility>
#include <vector>

#include <opencv2/imgproc.hpp>

#include "core/common/error.hpp"
#include "core/io/image_file.hpp"
#include "core/io/opencv_media.hpp"
#include "core/io/text_lines.hpp"

namespace fs = std::filesystem;

namespace blindnav::io {
namespace {

struct ListedImage {
    double t;
    fs::path file;
};

// 8-bit grey, and BGR when `keep_colour` and the image has colour, from an image of 1, 3 or 4
// channels of any depth. Grey is always converted from the colour (cv::cvtColor), never decoded as
// grey: libpng's grey conversion rounds differently (one level on about half the pixels of a
// rendered route), and that alone moved a synthetic route's map from 7.3 to 17.3 mm (L seed 1), so
// the same images must give the same grey whether read from a folder, with or without colour, or
// handed over in memory as `blindnav eval routes` does.
void to_grey_and_colour(cv::Mat image, bool keep_colour, SequenceImage* out) {
    if (image.depth() != CV_8U) {
        // 16-bit PNGs and the like: scaled to 8 bits as imread's grey mode does.
        image.convertTo(image, CV_8U, image.depth() == CV_16U ? 1.0 / 256 : 1.0);
    }
    if (image.channels() == 1) {
        out->grey = image;
        return;
    }
    cv::Mat bgr = image;
    if (image.channels() == 4)
        cv::cvtColor(image, bgr, cv::COLOR_BGRA2BGR);
    cv::cvtColor(bgr, out->grey, cv::COLOR_BGR2GRAY);
    if (keep_colour)
        out->bgr = bgr;
}

// Image files named in an index (or found in a folder), read one at a time.
class ListedSequence final : public ImageSequence {
  public:
    ListedSequence(std::vector<ListedImage> images, SequenceLayout layout)
        : images_(std::move(images)), layout_(layout) {}

    std::optional<SequenceImage> next() override {
        if (cursor_ >= images_.size()) {
            return std::nullopt;
        }
        const ListedImage& item = images_[cursor_++];
        const cv::Mat image = read_image(item.file.string());  // any depth, colour or grey, upright
        SequenceImage out{item.t, {}, {}, item.file.string()};
        to_grey_and_colour(image, colour_, &out);
        return out;
    }
    std::size_t size() const override { return images_.size(); }
    SequenceLayout layout() const override { return layout_; }

  private:
    std::vector<ListedImage> images_;
    SequenceLayout layout_;
    std::size_t cursor_ = 0;
};

class VideoSequence final : public ImageSequence {
  public:
    VideoSequence(const std::string& path, double fps) : path_(path) {
        capture_ = opencv_media().open_video(path);
        if (!capture_) {
            throw Error(path + ": cannot open as a video file");
        }
        const double container_fps = capture_->fps();
        fps_ = fps > 0 ? fps : (container_fps > 0 && std::isfinite(container_fps) ? container_fps : 0);
        const double count = capture_->frame_count();
        count_ = count > 0 && std::isfinite(count) ? static_cast<std::size_t>(count) : 0;
    }

    std::optional<SequenceImage> next() override {
        cv::Mat frame;
        if (!capture_->read(frame)) {
            return std::nullopt;
        }
        // Container stamps when the backend gives them (they stay 0 on some backends, then the
        // frame index and fps are used).
        const double msec = capture_->position_ms();
        double t = 0;
        if (index_ > 0 && msec > 0 && std::isfinite(msec)) {
            t = msec * 1e-3;
        } else if (fps_ > 0) {
            t = static_cast<double>(index_) / fps_;
        } else if (index_ > 0) {
            throw Error(path_ + ": the video has no timestamps; give its frame rate (--fps)");
        }
        if (index_ > 0 && t <= last_t_) {
            t = fps_ > 0 ? static_cast<double>(index_) / fps_ : last_t_ + 1e-3;
        }
        last_t_ = t;
        SequenceImage out{t, {}, {}, path_ + ":frame " + std::to_string(index_++)};
        to_grey_and_colour(frame, colour_, &out);
        return out;
    }
    std::size_t size() const override { return count_; }
    SequenceLayout layout() const override { return SequenceLayout::video; }

  private:
    std::string path_;
    std::unique_ptr<VideoReader> capture_;
    double fps_ = 0;
    std::size_t count_ = 0;
    std::size_t index_ = 0;
    double last_t_ = 0;
};

bool is_image_file(const fs::path& p) {
    static const std::array<std::string, 9> exts = {".png", ".jpg", ".jpeg", ".bmp", ".pgm",
                                                    ".ppm", ".tif", ".tiff", ".webp"};
    std::string ext = p.extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
    return std::find(exts.begin(), exts.end(), ext) != exts.end();
}

std::vector<fs::path> sorted_images(const fs::path& dir) {
    std::vector<fs::path> files;
    for (const auto& entry : fs::directory_iterator(dir)) {
        if (entry.is_regular_file() && is_image_file(entry.path())) {
            files.push_back(entry.path());
        }
    }
    std::sort(files.begin(), files.end());
    return files;
}

void check_increasing(const std::vector<ListedImage>& images, const std::string& index) {
    for (std::size_t i = 1; i < images.size(); ++i) {
        if (!(images[i].t > images[i - 1].t)) {
            throw Error(index + ": timestamps are not increasing at " + images[i].file.filename().string());
        }
    }
    if (images.empty()) {
        throw Error(index + ": the sequence has no images");
    }
}

std::unique_ptr<ImageSequence> open_tum(const fs::path& dir) {
    const std::string index = (dir / "rgb.txt").string();
    std::vector<ListedImage> images;
    for_each_record(index, [&](const std::vector<std::string>& f, int line) {
        if (f.size() < 2) {
            throw Error(index + ":" + std::to_string(line) + ": expected \"timestamp path\"");
        }
        images.push_back({parse_number(f[0], index, line), dir / f[1]});
    });
    check_increasing(images, index);
    return std::make_unique<ListedSequence>(std::move(images), SequenceLayout::tum);
}

std::unique_ptr<ImageSequence> open_kitti(const fs::path& dir) {
    const std::string times = (dir / "times.txt").string();
    std::vector<double> stamps;
    for_each_record(times, [&](const std::vector<std::string>& f, int line) {
        stamps.push_back(parse_number(f.at(0), times, line));
    });
    const std::vector<fs::path> files = sorted_images(dir / "image_0");
    if (files.size() != stamps.size()) {
        throw Error(times + ": has " + std::to_string(stamps.size()) + " timestamps but image_0 has " +
                    std::to_string(files.size()) + " images");
    }
    std::vector<ListedImage> images;
    for (std::size_t i = 0; i < files.size(); ++i) {
        images.push_back({stamps[i], files[i]});
    }
    check_increasing(images, times);
    return std::make_unique<ListedSequence>(std::move(images), SequenceLayout::kitti);
}

// EuRoC stamps are integer nanoseconds since the epoch; split them so that the conversion keeps
// all the precision a double has.
double nanoseconds_to_seconds(const std::string& field, const std::string& index, int line) {
    long long ns = 0;
    const auto [ptr, ec] = std::from_chars(field.data(), field.data() + field.size(), ns);
    if (ec != std::errc() || ptr != field.data() + field.size() || ns < 0) {
        return parse_number(field, index, line) * 1e-9;  // not an integer: accept a plain number
    }
    return static_cast<double>(ns / 1000000000LL) + static_cast<double>(ns % 1000000000LL) * 1e-9;
}

std::unique_ptr<ImageSequence> open_euroc(const fs::path& cam_dir) {
    const std::string index = (cam_dir / "data.csv").string();
    std::vector<ListedImage> images;
    for_each_record(index, [&](const std::vector<std::string>& f, int line) {
        if (f.size() < 2) {
            throw Error(index + ":" + std::to_string(line) + ": expected \"timestamp_ns,filename\"");
        }
        images.push_back({nanoseconds_to_seconds(f[0], index, line), cam_dir / "data" / f[1]});
    });
    check_increasing(images, index);
    return std::make_unique<ListedSequence>(std::move(images), SequenceLayout::euroc);
}

std::unique_ptr<ImageSequence> open_folder(const fs::path& dir, double fps) {
    const std::vector<fs::path> files = sorted_images(dir);
    if (files.empty()) {
        throw Error(dir.string() + ": no images found (and no rgb.txt, times.txt or mav0/cam0/data.csv)");
    }
    if (!(fps > 0)) {
        throw Error(dir.string() + ": a plain folder of images needs a frame rate (--fps)");
    }
    std::vector<ListedImage> images;
    for (std::size_t i = 0; i < files.size(); ++i) {
        images.push_back({static_cast<double>(i) / fps, files[i]});
    }
    return std::make_unique<ListedSequence>(std::move(images), SequenceLayout::image_folder);
}

}  // namespace

const char* to_string(SequenceLayout layout) {
    switch (layout) {
        case SequenceLayout::tum:
            return "tum";
        case SequenceLayout::kitti:
            return "kitti";
        case SequenceLayout::euroc:
            return "euroc";
        case SequenceLayout::image_folder:
            return "folder";
        case SequenceLayout::video:
            return "video";
    }
    return "unknown";
}

namespace {

std::unique_ptr<ImageSequence> open_layout(const std::string& path, const SequenceOptions& options) {
    const fs::path p(path);
    std::error_code ec;
    if (fs::is_regular_file(p, ec)) {
        return std::make_unique<VideoSequence>(path, options.fps);
    }
    if (!fs::is_directory(p, ec)) {
        throw Error(path + ": no such image sequence (not a folder or a video file)");
    }
    if (fs::exists(p / "rgb.txt")) {
        return open_tum(p);
    }
    if (fs::exists(p / "times.txt") && fs::is_directory(p / "image_0")) {
        return open_kitti(p);
    }
    if (fs::exists(p / "mav0" / "cam0" / "data.csv")) {
        return open_euroc(p / "mav0" / "cam0");
    }
    if (fs::exists(p / "data.csv") && fs::is_directory(p / "data")) {
        return open_euroc(p);
    }
    return open_folder(p, options.fps);
}

}  // namespace

std::unique_ptr<ImageSequence> open_image_sequence(const std::string& path, const SequenceOptions& options) {
    std::unique_ptr<ImageSequence> sequence = open_layout(path, options);
    sequence->set_colour(options.colour);
    return sequence;
}

}  // namespace blindnav::io
