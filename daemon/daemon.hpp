#pragma once
// blindnavd's wiring. Threads and what they own:
//   capture   the frame source (V4L2 camera, reconnected when it vanishes; or a replay)
//   pipeline  the mode session: tracking + guidance (record's local mapping has its own thread)
//   detector  the obstacle detector, on the newest frame, at a bounded rate
//   output    speech synthesis and hand-over to the audio and haptic players (their own threads)
//   control   the caller's thread: button gestures, USB maps, health for the systemd watchdog
// Stages exchange frames, detections and announcements through the bounded lock-free rings; a frame
// a stage cannot take is dropped and counted, never queued into latency. Mode changes and other
// actions are queued to the pipeline thread, which alone touches the session.

#include <atomic>
#include <chrono>
#include <deque>
#include <fstream>
#include <memory>
#include <mutex>
#include <ostream>
#include <string>
#include <thread>

#include <nlohmann/json.hpp>
#include <opencv2/core/mat.hpp>

#include "core/camera/camera_settings.hpp"
#include "core/common/ring_buffer.hpp"
#include "daemon/config.hpp"
#include "daemon/map_store.hpp"
#include "daemon/mode_session.hpp"
#include "daemon/output_stage.hpp"
#include "daemon/pipeline_stats.hpp"
#include "daemon/state_store.hpp"
#include "drivers/buttons/gestures.hpp"
#include "drivers/camera/frame_source.hpp"

namespace blindnav::detect {
class Detector;
}
namespace blindnav::drivers {
class AlsaOutput;
class AudioPlayer;
class HapticPlayer;
class HidButtons;
class InProcessLines;
class OutputLines;
class Speech;
}  // namespace blindnav::drivers

namespace blindnav::daemon {

struct PipelineFrame {
    cv::Mat grey;
    double t = 0;
    std::chrono::steady_clock::time_point captured{};
    cv::Mat bgr;  // the colour frame for the detector, when the camera gives one (else it gets grey)
};

class Daemon {
  public:
    // Opens every device the config names. Throws blindnav::Error for what cannot work at all (bad
    // calibration, no map store, an audio device that cannot be opened); a missing camera or button
    // device is not fatal: the daemon waits for it and says so.
    Daemon(DaemonConfig config, std::ostream& log);
    ~Daemon();  // ends the current mode properly (a recording is saved), then stops the threads
    Daemon(const Daemon&) = delete;
    Daemon& operator=(const Daemon&) = delete;

    // The control loop's work; call every few tens of milliseconds from one thread.
    void tick();
    // Every thread made progress recently (what the systemd watchdog is fed on).
    bool healthy() const;
    bool quit_requested() const { return quit_.load(); }
    // One control-socket line; returns the answer line.
    std::string handle_command(const std::string& line);
    // Blocks until the pipeline has run every action queued so far.
    void wait_idle_queue() const;

  private:
    struct Action {
        std::string name, arg;
    };
    void enqueue(std::string name, std::string arg = {});
    void capture_loop();
    void pipeline_loop();
    void detector_loop();
    void run_action(const Action& a);
    void announce(Announcement a);
    void end_session();
    void start_mode(const std::string& mode);
    std::string chosen_map();
    void persist();
    void update_status();
    nlohmann::json status_json() const;
    void on_gesture(const drivers::ButtonGesture& g);
    void check_usb();

    DaemonConfig config_;
    std::ostream& log_;
    camera::CameraSettings camera_;
    MapStore store_;
    PersistentState state_;

    // Devices (null when absent or disabled).
    std::unique_ptr<drivers::Speech> speech_;
    std::unique_ptr<drivers::AlsaOutput> pcm_;
    std::unique_ptr<drivers::AudioPlayer> audio_;
    std::unique_ptr<drivers::OutputLines> lines_;
    drivers::InProcessLines* in_process_lines_ = nullptr;
    std::unique_ptr<drivers::HapticPlayer> haptics_;
    std::unique_ptr<drivers::HidButtons> buttons_;
    std::unique_ptr<detect::Detector> detector_;
    std::unique_ptr<OutputStage> output_;

    // Rings between stages.
    RingBuffer<PipelineFrame> frames_{4, Overflow::drop_oldest};
    RingBuffer<PipelineFrame> detect_in_{2, Overflow::drop_oldest};
    RingBuffer<DetectionBatch> detect_out_{2, Overflow::drop_oldest};

    // Capture side.
    mutable std::mutex source_mutex_;
    std::unique_ptr<drivers::FrameSource> source_;
    std::string pending_replay_;
    std::atomic<bool> replay_fast_{false};
    std::string source_state_ = "none";  // under source_mutex_

    // Pipeline side (pipeline thread only, except where atomic or locked).
    std::unique_ptr<ModeSession> session_;
    std::string mode_ = "idle";
    std::optional<Announcement> last_announcement_;
    std::ofstream events_;
    DetectionBatch latest_detections_;
    bool fresh_detections_ = false;
    std::chrono::steady_clock::time_point next_detection_{};

    mutable std::mutex actions_mutex_;
    std::deque<Action> actions_;
    std::atomic<std::uint64_t> actions_queued_{0}, actions_done_{0};

    std::mutex gestures_mutex_;
    drivers::GestureDetector gestures_;
    std::chrono::steady_clock::time_point start_time_, next_usb_check_{};
    bool usb_present_ = false;

    // Statistics.
    std::atomic<std::uint64_t> announced_{0};
    std::atomic<std::uint64_t> captured_{0}, processed_{0}, stale_dropped_{0}, detections_run_{0};
    LatencyWindow capture_to_processed_, detect_ms_;
    mutable std::mutex status_mutex_;
    nlohmann::json status_;

    std::atomic<std::int64_t> capture_beat_{0}, pipeline_beat_{0};
    std::atomic<bool> stop_{false}, quit_{false};
    std::thread capture_thread_, pipeline_thread_, detector_thread_, buttons_thread_;
};

}  // namespace blindnav::daemon
