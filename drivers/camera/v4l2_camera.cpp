#include "drivers/camera/v4l2_camera.hpp"

#include <cerrno>
#include <cstring>
#include <vector>

#include <fcntl.h>
#include <linux/videodev2.h>
#include <poll.h>
#include <sys/ioctl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include <opencv2/imgproc.hpp>

#include "core/common/error.hpp"

namespace blindnav::drivers {
namespace {

int xioctl(int fd, unsigned long request, void* arg) {
    int r;
    do {
        r = ioctl(fd, request, arg);
    } while (r == -1 && errno == EINTR);
    return r;
}

std::string errno_text() {
    return std::strerror(errno);
}

}  // namespace

V4l2Camera::V4l2Camera(const V4l2Settings& settings) : settings_(settings) {
    struct stat st {};
    if (stat(settings_.device.c_str(), &st) != 0)
        throw Error(settings_.device + ": no camera there (" + errno_text() + ")");
    if (!S_ISCHR(st.st_mode))
        throw Error(settings_.device + ": not a device");
    fd_ = open(settings_.device.c_str(), O_RDWR | O_NONBLOCK | O_CLOEXEC);
    if (fd_ < 0)
        throw Error(settings_.device + ": cannot open the camera (" + errno_text() + ")");
    try {
        v4l2_capability cap{};
        if (xioctl(fd_, VIDIOC_QUERYCAP, &cap) != 0)
            throw Error(settings_.device + ": not a V4L2 device (" + errno_text() + ")");
        const std::uint32_t caps =
            (cap.capabilities & V4L2_CAP_DEVICE_CAPS) ? cap.device_caps : cap.capabilities;
        if (!(caps & V4L2_CAP_VIDEO_CAPTURE))
            throw Error(settings_.device + ": not a video capture device");
        if (!(caps & V4L2_CAP_STREAMING))
            throw Error(settings_.device + ": does not support streaming capture");
        negotiate();
        start_streaming();
    } catch (...) {
        close_device();
        throw;
    }
}

V4l2Camera::~V4l2Camera() {
    close_device();
}

void V4l2Camera::negotiate() {
    // The cheapest conversion first: GREY is copied, YUYV gives its luma, MJPEG must be decoded. With
    // colour wanted, GREY comes last (it has none).
    std::string tried;
    const std::vector<PixelFormat> order =
        settings_.colour ? std::vector{PixelFormat::yuyv, PixelFormat::mjpeg, PixelFormat::grey}
                         : std::vector{PixelFormat::grey, PixelFormat::yuyv, PixelFormat::mjpeg};
    for (PixelFormat f : order) {
        v4l2_format fmt{};
        fmt.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
        fmt.fmt.pix.width = static_cast<std::uint32_t>(settings_.width);
        fmt.fmt.pix.height = static_cast<std::uint32_t>(settings_.height);
        fmt.fmt.pix.pixelformat = fourcc_of(f);
        fmt.fmt.pix.field = V4L2_FIELD_NONE;
        tried += std::string(tried.empty() ? "" : ", ") + to_string(f);
        if (xioctl(fd_, VIDIOC_S_FMT, &fmt) != 0)
            continue;
        // The driver may answer with another format or size: take only an exact match.
        if (fmt.fmt.pix.pixelformat != fourcc_of(f) ||
            fmt.fmt.pix.width != static_cast<std::uint32_t>(settings_.width) ||
            fmt.fmt.pix.height != static_cast<std::uint32_t>(settings_.height))
            continue;
        format_ = f;
        stride_ = fmt.fmt.pix.bytesperline;
        if (stride_ == 0)
            stride_ = static_cast<std::size_t>(settings_.width) * (f == PixelFormat::yuyv ? 2 : 1);
        v4l2_streamparm parm{};
        parm.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
        parm.parm.capture.timeperframe.numerator = 1000;
        parm.parm.capture.timeperframe.denominator = static_cast<std::uint32_t>(settings_.fps * 1000);
        xioctl(fd_, VIDIOC_S_PARM, &parm);  // not every driver sets a rate; frames then come as they come
        return;
    }
    throw Error(settings_.device + ": offers none of " + tried + " at " + std::to_string(settings_.width) +
                "x" + std::to_string(settings_.height));
}

void V4l2Camera::start_streaming() {
    v4l2_requestbuffers req{};
    req.count = settings_.buffers;
    req.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
    req.memory = V4L2_MEMORY_MMAP;
    if (xioctl(fd_, VIDIOC_REQBUFS, &req) != 0 || req.count < 2)
        throw Error(settings_.device + ": cannot get capture buffers (" + errno_text() + ")");
    for (std::uint32_t i = 0; i < req.count; ++i) {
        v4l2_buffer buf{};
        buf.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
        buf.memory = V4L2_MEMORY_MMAP;
        buf.index = i;
        if (xioctl(fd_, VIDIOC_QUERYBUF, &buf) != 0)
            throw Error(settings_.device + ": cannot query buffer (" + errno_text() + ")");
        void* p = mmap(nullptr, buf.length, PROT_READ | PROT_WRITE, MAP_SHARED, fd_, buf.m.offset);
        if (p == MAP_FAILED)
            throw Error(settings_.device + ": cannot map buffer (" + errno_text() + ")");
        buffers_.push_back({p, buf.length});
        if (xioctl(fd_, VIDIOC_QBUF, &buf) != 0)
            throw Error(settings_.device + ": cannot queue buffer (" + errno_text() + ")");
    }
    v4l2_buf_type type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
    if (xioctl(fd_, VIDIOC_STREAMON, &type) != 0)
        throw Error(settings_.device + ": cannot start streaming (" + errno_text() + ")");
    streaming_ = true;
}

void V4l2Camera::close_device() {
    if (fd_ < 0)
        return;
    if (streaming_) {
        v4l2_buf_type type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
        xioctl(fd_, VIDIOC_STREAMOFF, &type);
        streaming_ = false;
    }
    for (const Buffer& b : buffers_)
        munmap(b.start, b.length);
    buffers_.clear();
    close(fd_);
    fd_ = -1;
}

CaptureResult V4l2Camera::next() {
    CaptureResult r;
    if (fd_ < 0) {
        r.status = SourceStatus::disconnected;
        r.message = settings_.device + ": closed";
        return r;
    }
    pollfd pfd{fd_, POLLIN, 0};
    const int timeout_ms = static_cast<int>(2000.0 / settings_.fps) + 1;
    const int n = poll(&pfd, 1, timeout_ms);
    if (n == 0 || (n < 0 && errno == EINTR))
        return r;  // timeout
    if (n < 0 || (pfd.revents & (POLLERR | POLLHUP | POLLNVAL))) {
        r.status = SourceStatus::disconnected;
        r.message = settings_.device + ": the camera stopped answering";
        close_device();
        return r;
    }
    v4l2_buffer buf{};
    buf.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
    buf.memory = V4L2_MEMORY_MMAP;
    if (xioctl(fd_, VIDIOC_DQBUF, &buf) != 0) {
        if (errno == EAGAIN)
            return r;
        r.status = SourceStatus::disconnected;
        r.message = settings_.device + ": " + errno_text();
        close_device();
        return r;
    }
    try {
        if (buf.index >= buffers_.size())
            throw Error(settings_.device + ": driver returned an unknown buffer");
        const auto* data = static_cast<const std::uint8_t*>(buffers_[buf.index].start);
        const std::size_t bytes = std::min<std::size_t>(buf.bytesused, buffers_[buf.index].length);
        if (settings_.colour)
            r.frame.bgr = to_bgr(format_, data, bytes, settings_.width, settings_.height, stride_);
        if (format_ == PixelFormat::mjpeg && !r.frame.bgr.empty())
            cv::cvtColor(r.frame.bgr, r.frame.grey, cv::COLOR_BGR2GRAY);  // decoded once
        else
            r.frame.grey = to_grey(format_, data, bytes, settings_.width, settings_.height, stride_);
        r.frame.t =
            static_cast<double>(buf.timestamp.tv_sec) + 1e-6 * static_cast<double>(buf.timestamp.tv_usec);
        r.frame.sequence = sequence_++;
        r.status = SourceStatus::frame;
    } catch (const Error& e) {
        r.status = SourceStatus::timeout;  // a corrupt frame is skipped, not fatal
        r.message = e.what();
    }
    xioctl(fd_, VIDIOC_QBUF, &buf);
    return r;
}

std::string V4l2Camera::describe() const {
    return settings_.device + " " + std::to_string(settings_.width) + "x" + std::to_string(settings_.height) +
           " " + to_string(format_);
}

}  // namespace blindnav::drivers
