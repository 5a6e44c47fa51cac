#include "core/camera/camera_settings.hpp"

#include <cmath>
#include <fstream>
#include <sstream>

#include <opencv2/core.hpp>

#include "core/common/error.hpp"

// OpenCV's FileStorage reads these files: ORB-SLAM settings start with "%YAML:1.0", a directive
// that YAML 1.2 parsers (yaml-cpp) reject, and OpenCV calibration output uses !!opencv-matrix
// tags. Using the reader that wrote them keeps users' files working unchanged.

namespace blindnav::camera {
namespace {

class Reader {
  public:
    Reader(const cv::FileStorage& fs, std::string path) : fs_(fs), path_(std::move(path)) {}

    bool has(const std::string& key) const { return !fs_[key].empty() && !fs_[key].isNone(); }

    double real(const std::string& key) const {
        const cv::FileNode node = fs_[key];
        if (node.empty() || node.isNone()) {
            fail(key, "is missing");
        }
        if (!node.isReal() && !node.isInt()) {
            fail(key, "must be a number");
        }
        const double v = static_cast<double>(node);
        if (!std::isfinite(v)) {
            fail(key, "must be finite");
        }
        return v;
    }
    double real_or(const std::string& key, double fallback) const { return has(key) ? real(key) : fallback; }

    int integer(const std::string& key) const {
        const double v = real(key);
        if (v != std::floor(v) || std::abs(v) > 1e9) {
            fail(key, "must be an integer");
        }
        return static_cast<int>(v);
    }
    int integer_or(const std::string& key, int fallback) const { return has(key) ? integer(key) : fallback; }

    std::string text(const std::string& key) const {
        const cv::FileNode node = fs_[key];
        if (!node.isString()) {
            fail(key, "must be a string");
        }
        return static_cast<std::string>(node);
    }

    cv::Mat matrix(const std::string& key) const {
        cv::Mat m;
        try {
            fs_[key] >> m;
        } catch (const cv::Exception&) {
            fail(key, "is not a matrix");
        }
        if (m.empty()) {
            fail(key, "is missing or empty");
        }
        m.convertTo(m, CV_64F);
        return m;
    }

    [[noreturn]] void fail(const std::string& key, const std::string& what) const {
        throw Error(path_ + ": " + key + " " + what);
    }

  private:
    const cv::FileStorage& fs_;
    std::string path_;
};

CameraSettings read_orbslam(const Reader& r, const std::string& path) {
    // ORB-SLAM3 names the first camera "Camera1"; ORB-SLAM2 names it "Camera".
    const std::string prefix = r.has("Camera1.fx") ? "Camera1." : "Camera.";
    if (r.has("Camera.type")) {
        const std::string type = r.text("Camera.type");
        if (type != "PinHole") {
            r.fail("Camera.type", "is \"" + type + "\", which is not supported (supported: \"PinHole\")");
        }
    }
    Distortion d;
    d.k1 = r.real_or(prefix + "k1", 0);
    d.k2 = r.real_or(prefix + "k2", 0);
    d.p1 = r.real_or(prefix + "p1", 0);
    d.p2 = r.real_or(prefix + "p2", 0);
    d.k3 = r.real_or(prefix + "k3", 0);
    CameraSettings s;
    s.camera = PinholeCamera(r.real(prefix + "fx"), r.real(prefix + "fy"), r.real(prefix + "cx"),
                             r.real(prefix + "cy"), r.integer("Camera.width"), r.integer("Camera.height"), d);
    s.fps = r.real_or("Camera.fps", 30.0);
    s.readout_s = r.real_or("Camera.readout", 0.0);
    s.orb.n_features = r.integer_or("ORBextractor.nFeatures", s.orb.n_features);
    s.orb.scale_factor = r.real_or("ORBextractor.scaleFactor", s.orb.scale_factor);
    s.orb.n_levels = r.integer_or("ORBextractor.nLevels", s.orb.n_levels);
    s.orb.ini_th_fast = r.integer_or("ORBextractor.iniThFAST", s.orb.ini_th_fast);
    s.orb.min_th_fast = r.integer_or("ORBextractor.minThFAST", s.orb.min_th_fast);
    s.source = path;
    return s;
}

CameraSettings read_opencv_calibration(const Reader& r, const std::string& path) {
    const cv::Mat k = r.matrix("camera_matrix");
    if (k.rows != 3 || k.cols != 3) {
        r.fail("camera_matrix", "must be 3x3");
    }
    Distortion d;
    if (r.has("distortion_coefficients")) {
        const cv::Mat dc = r.matrix("distortion_coefficients").reshape(1, 1);
        const int n = dc.cols;
        if (n != 4 && n != 5 && n != 8 && n != 12 && n != 14) {
            r.fail("distortion_coefficients", "must have 4, 5, 8, 12 or 14 values");
        }
        for (int i = 5; i < n; ++i) {
            if (dc.at<double>(0, i) != 0) {
                r.fail("distortion_coefficients",
                       "uses the rational/thin-prism model, which is not supported");
            }
        }
        d.k1 = dc.at<double>(0, 0);
        d.k2 = dc.at<double>(0, 1);
        d.p1 = dc.at<double>(0, 2);
        d.p2 = dc.at<double>(0, 3);
        d.k3 = n >= 5 ? dc.at<double>(0, 4) : 0;
    }
    CameraSettings s;
    s.camera = PinholeCamera(k.at<double>(0, 0), k.at<double>(1, 1), k.at<double>(0, 2), k.at<double>(1, 2),
                             r.integer("image_width"), r.integer("image_height"), d);
    s.fps = r.real_or("fps", 30.0);
    s.source = path;
    return s;
}

}  // namespace

void validate(const CameraSettings& s, const std::string& origin) {
    auto fail = [&](const std::string& what) { throw Error(origin + ": " + what); };
    const PinholeCamera& c = s.camera;
    if (c.width() <= 0 || c.height() <= 0 || c.width() > 20000 || c.height() > 20000) {
        fail("image size " + std::to_string(c.width()) + "x" + std::to_string(c.height()) + " is not valid");
    }
    if (!(c.fx() > 0) || !(c.fy() > 0)) {
        fail("focal length must be positive (fx=" + std::to_string(c.fx()) +
             ", fy=" + std::to_string(c.fy()) + ")");
    }
    if (!(c.cx() >= 0 && c.cx() < c.width() && c.cy() >= 0 && c.cy() < c.height())) {
        std::ostringstream m;
        m << "principal point (cx=" << c.cx() << ", cy=" << c.cy() << ") is outside the " << c.width() << "x"
          << c.height() << " image";
        fail(m.str());
    }
    if (!(s.fps > 0 && s.fps <= 1000)) {
        fail("Camera.fps must be in (0, 1000]");
    }
    // Longer than a frame's time would be a line time given for a readout.
    if (!(s.readout_s >= 0 && s.readout_s <= 1.0 / s.fps)) {
        fail("Camera.readout must be in [0, 1/fps] seconds (top row to bottom row)");
    }
    const OrbSettings& o = s.orb;
    if (o.n_features < 50 || o.n_features > 100000) {
        fail("ORBextractor.nFeatures must be in [50, 100000]");
    }
    if (!(o.scale_factor > 1.0 && o.scale_factor <= 4.0)) {
        fail("ORBextractor.scaleFactor must be in (1, 4]");
    }
    if (o.n_levels < 1 || o.n_levels > 32) {
        fail("ORBextractor.nLevels must be in [1, 32]");
    }
    if (o.min_th_fast < 1 || o.ini_th_fast < o.min_th_fast || o.ini_th_fast > 255) {
        fail("ORBextractor FAST thresholds must satisfy 1 <= minThFAST <= iniThFAST <= 255");
    }
}

CameraSettings load_camera_settings(const std::string& path) {
    if (!std::ifstream(path).good()) {
        throw Error(path + ": cannot open camera settings file");
    }
    cv::FileStorage fs;
    try {
        fs.open(path, cv::FileStorage::READ | cv::FileStorage::FORMAT_YAML);
    } catch (const cv::Exception& e) {
        throw Error(path + ": not a valid YAML settings file (" + e.err + ")");
    }
    if (!fs.isOpened()) {
        throw Error(path + ": not a valid YAML settings file");
    }
    const Reader reader(fs, path);
    CameraSettings s;
    if (reader.has("camera_matrix")) {
        s = read_opencv_calibration(reader, path);
    } else if (reader.has("Camera.fx") || reader.has("Camera1.fx") || reader.has("Camera.type")) {
        s = read_orbslam(reader, path);
    } else {
        reader.fail("Camera.fx",
                    "is missing (expected ORB-SLAM keys Camera.fx/Camera1.fx or OpenCV's camera_matrix)");
    }
    validate(s, path);
    return s;
}

void save_camera_settings(const CameraSettings& s, const std::string& path) {
    std::ofstream out(path);
    if (!out) {
        throw Error(path + ": cannot write camera settings");
    }
    const PinholeCamera& c = s.camera;
    const Distortion& d = c.distortion();
    out.precision(17);
    out << "%YAML:1.0\n"
        << "# Camera settings (ORB-SLAM2 form), written by blindnav.\n"
        << "Camera.type: \"PinHole\"\n"
        << "Camera.fx: " << c.fx() << "\nCamera.fy: " << c.fy() << "\nCamera.cx: " << c.cx()
        << "\nCamera.cy: " << c.cy() << "\nCamera.k1: " << d.k1 << "\nCamera.k2: " << d.k2
        << "\nCamera.p1: " << d.p1 << "\nCamera.p2: " << d.p2 << "\nCamera.k3: " << d.k3
        << "\nCamera.width: " << c.width() << "\nCamera.height: " << c.height() << "\nCamera.fps: " << s.fps
        << "\nCamera.RGB: 1\n";
    if (s.readout_s > 0)
        out << "Camera.readout: " << s.readout_s << "\n";
    out << "ORBextractor.nFeatures: " << s.orb.n_features
        << "\nORBextractor.scaleFactor: " << s.orb.scale_factor
        << "\nORBextractor.nLevels: " << s.orb.n_levels << "\nORBextractor.iniThFAST: " << s.orb.ini_th_fast
        << "\nORBextractor.minThFAST: " << s.orb.min_th_fast << "\n";
    if (!out) {
        throw Error(path + ": write failed");
    }
}

}  // namespace blindnav::camera
