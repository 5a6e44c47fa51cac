#include "core/sim/sequence_writer.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <thread>

#include <nlohmann/json.hpp>

#include "core/camera/camera_settings.hpp"
#include "core/common/error.hpp"
#include "core/common/ring_buffer.hpp"
#include "core/io/png_codec.hpp"
#include "core/io/trajectory_io.hpp"

namespace blindnav::sim {
namespace {

using nlohmann::ordered_json;

double r6(double v) {
    return std::round(v * 1e6) / 1e6;
}
ordered_json ground(const Eigen::Vector2d& g) {
    return {r6(g.x()), r6(g.y())};
}

ordered_json conventions() {
    return {{"world", "right-handed, y up, floor at y = 0, metres; ground points are (x, z)"},
            {"camera",
             "x right, y down, z forward; groundtruth.txt is camera-to-world (TUM: t tx ty tz qx qy qz qw)"},
            {"right_hand", "facing ground direction (fx, fz), the right hand points to (-fz, fx)"},
            {"angles", "degrees, positive when the route lies to the walker's right"},
            {"lateral_m", "ground-plane distance from the record pass's camera path"},
            {"off_route_threshold_m", 0.60},
            {"look_ahead_m", 1.5},
            {"obstacle_distance_m",
             "horizontal distance from the camera centre to the nearest point of the board"}};
}

ordered_json header(const Simulation& sim, Pass pass) {
    const SceneSpec& spec = sim.spec();
    const SimCamera& cam = sim.camera();
    ordered_json j;
    j["format"] = "blindnav-sim/1";
    j["conventions"] = conventions();
    j["name"] = spec.name;
    j["seed"] = spec.seed;
    j["pass"] = to_string(pass);
    j["kind"] = spec.outdoor ? "outdoor" : "indoor";
    j["eye_height"] = spec.eye_height;
    j["fps"] = cam.fps;
    j["camera"] = {{"width", cam.width}, {"height", cam.height},    {"fx", cam.fx},
                   {"fy", cam.fy},       {"k1", cam.distortion.k1}, {"k2", cam.distortion.k2}};
    ordered_json route = ordered_json::array();
    for (const auto& p : spec.route)
        route.push_back(ground(p));
    j["route"] = route;
    j["route_length_m"] = r6(geometry::Polyline2d(spec.route).length());
    ordered_json recorded = ordered_json::array();
    for (const auto& p : sim.recorded_path().points())
        recorded.push_back(ground(p));
    j["recorded_path"] = recorded;
    ordered_json obstacles = ordered_json::array();
    ordered_json excursions = ordered_json::array();
    if (pass == Pass::navigate) {
        for (std::size_t i = 0; i < sim.obstacles().size(); ++i) {
            const Obstacle& o = sim.obstacles()[i];
            obstacles.push_back({{"id", i},
                                 {"class", o.label},
                                 {"photo", o.photo},
                                 {"position", ground(o.centre)},
                                 {"facing", ground(o.facing)},
                                 {"width", r6(o.width)},
                                 {"height", r6(o.height)},
                                 {"on_route", o.on_route}});
        }
        for (const Excursion& e : sim.plan(pass).excursions) {
            excursions.push_back(
                {{"start_m", r6(e.start_s)}, {"duration_s", r6(e.duration)}, {"offset_m", r6(e.offset)}});
        }
    }
    j["obstacles"] = obstacles;
    j["excursions"] = excursions;
    return j;
}

ordered_json frame_json(std::size_t i, const RenderedFrame& f, const Simulation& sim) {
    ordered_json seen = ordered_json::array();
    for (const ObstacleInView& o : f.label.obstacles) {
        seen.push_back({{"id", o.obstacle},
                        {"class", sim.obstacles()[static_cast<std::size_t>(o.obstacle)].label},
                        {"distance_m", r6(o.distance_m)},
                        {"visible_px", o.visible_pixels},
                        {"box", {o.box.x, o.box.y, o.box.width, o.box.height}}});
    }
    return {{"i", i},
            {"t", r6(f.t)},
            {"lateral_m", r6(f.label.lateral_m)},
            {"signed_lateral_m", r6(f.label.signed_lateral_m)},
            {"off_route", f.label.off_route},
            {"angle_to_route_deg", r6(f.label.angle_to_route_deg)},
            {"route_s", r6(f.label.route_s)},
            {"obstacles", seen}};
}

// PNG encoding takes longer than rendering: a second thread encodes while the first renders,
// fed through the project's ring buffer (reject policy: the renderer waits, nothing is dropped).
class ImageWriterThread {
  public:
    ImageWriterThread() : queue_(16, Overflow::reject), thread_([this] { run(); }) {}
    ~ImageWriterThread() { finish(); }

    void write(std::string path, cv::Mat image) {
        Job job{std::move(path), std::move(image)};
        while (!queue_.push(job))
            std::this_thread::yield();
    }
    // Waits for every queued image; throws the first write error.
    void finish() {
        if (thread_.joinable()) {
            done_.store(true, std::memory_order_release);
            thread_.join();
        }
        if (!error_.empty()) {
            const std::string e = error_;
            error_.clear();
            throw Error(e);
        }
    }

  private:
    struct Job {
        std::string path;
        cv::Mat image;
    };
    void run() {
        for (;;) {
            auto job = queue_.pop();
            if (!job) {
                if (done_.load(std::memory_order_acquire) && queue_.size_approx() == 0)
                    return;
                std::this_thread::sleep_for(std::chrono::microseconds(200));
                continue;
            }
            if (!error_.empty())
                continue;
            try {
                io::write_png(job->path, job->image, 1);  // fast: a route is hundreds of frames
            } catch (const Error& e) {
                error_ = e.what();
            }
        }
    }
    RingBuffer<Job> queue_;
    std::atomic<bool> done_{false};
    std::string error_;  // written by the worker only, read after join
    std::thread thread_;
};

}  // namespace

void write_pass(Simulation& sim, Pass pass, const std::string& dir, const WriteOptions& options) {
    namespace fs = std::filesystem;
    std::error_code ec;
    fs::create_directories(fs::path(dir) / "rgb", ec);
    if (ec)
        throw Error(dir + ": cannot create folder (" + ec.message() + ")");

    const camera::CameraSettings settings = sim.camera_settings();
    camera::save_camera_settings(settings, (fs::path(dir) / "camera.yaml").string());

    std::ofstream index(fs::path(dir) / "rgb.txt");
    index << "# color images\n# timestamp filename\n";
    io::Trajectory gt;
    ordered_json scene = header(sim, pass);
    ordered_json frames = ordered_json::array();
    ImageWriterThread images;
    const std::size_t total = sim.frame_count(pass);
    for (std::size_t i = 0; i < total; ++i) {
        const RenderedFrame f = sim.frame(pass, i);
        char name[32];
        std::snprintf(name, sizeof name, "rgb/%06zu.png", i);
        if (options.images)
            images.write((fs::path(dir) / name).string(), f.bgr);
        char stamp[32];
        std::snprintf(stamp, sizeof stamp, "%.6f", f.t);
        index << stamp << " " << name << "\n";
        gt.push_back({f.t, f.camera_to_world});
        frames.push_back(frame_json(i, f, sim));
        if (options.progress)
            options.progress(i + 1, total);
    }
    images.finish();
    if (!index)
        throw Error(dir + "/rgb.txt: write failed");
    io::write_tum((fs::path(dir) / "groundtruth.txt").string(), gt);
    scene["frames"] = frames;
    std::ofstream out(fs::path(dir) / "scene.json");
    out << scene.dump(1) << "\n";
    if (!out)
        throw Error(dir + "/scene.json: write failed");
}

}  // namespace blindnav::sim
