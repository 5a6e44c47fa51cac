#include "daemon/daemon.hpp"

#include <filesystem>
#include <sstream>
#include <string_view>

#include "core/common/error.hpp"
#include "core/detect/detector.hpp"
#include "core/detect/model_manifest.hpp"
#include "drivers/audio/alsa_output.hpp"
#include "drivers/audio/audio_player.hpp"
#include "drivers/audio/speech.hpp"
#include "drivers/buttons/hid_buttons.hpp"
#include "drivers/camera/reconnecting_camera.hpp"
#include "drivers/camera/replay_source.hpp"
#include "drivers/camera/v4l2_camera.hpp"
#include "drivers/haptics/gpiod_lines.hpp"
#include "drivers/haptics/haptic_player.hpp"
#include "drivers/haptics/output_lines.hpp"

namespace blindnav::daemon {
namespace {

using Clock = std::chrono::steady_clock;

std::int64_t now_ms() {
    return std::chrono::duration_cast<std::chrono::milliseconds>(Clock::now().time_since_epoch()).count();
}

const std::vector<std::string> kModeCycle{"idle", "navigate", "verify", "record"};

// The prompts every walk needs, synthesized at start so that the first cues are not late.
const std::vector<std::string> kWarmPrompts{"Finding position. Wait.",
                                            "Position lost. Stop and wait.",
                                            "Still lost. Turn slowly left",
                                            "Still lost. Turn slowly right",
                                            "Position found",
                                            "Off route, go left",
                                            "Off route, go right",
                                            "Back on route",
                                            "Turn left",
                                            "Turn right",
                                            "Bear left",
                                            "Bear right",
                                            "Turn around",
                                            "You have arrived"};

}  // namespace

Daemon::Daemon(DaemonConfig config, std::ostream& log)
    : config_(std::move(config)),
      log_(log),
      camera_(camera::load_camera_settings(config_.camera.calibration)),
      store_(config_.maps.store, config_.maps.max_map_bytes),
      gestures_({config_.buttons.long_press_s, config_.buttons.double_press_s}),
      start_time_(Clock::now()) {
    std::string warning;
    state_ = load_state(config_.state_file, &warning);
    if (!warning.empty())
        log_ << "daemon: " << warning << std::endl;

    // Output devices first: everything after may need to say something.
    speech_ = std::make_unique<drivers::Speech>(
        drivers::SpeechSettings{config_.audio.voice, config_.audio.words_per_minute});
    drivers::AlsaSettings alsa;
    alsa.device = config_.audio.device;
    alsa.sample_rate = speech_->sample_rate();
    alsa.extra_config = config_.audio.alsa_config;
    pcm_ = std::make_unique<drivers::AlsaOutput>(alsa);
    audio_ = std::make_unique<drivers::AudioPlayer>(
        *pcm_, drivers::AudioPlayerOptions{.volume = config_.audio.volume});
    if (config_.haptics.backend == "gpio") {
        lines_ = std::make_unique<drivers::GpiodLines>(config_.haptics.chip, config_.haptics.lines);
    } else if (config_.haptics.backend == "in_process") {
        auto lines = std::make_unique<drivers::InProcessLines>(2);
        in_process_lines_ = lines.get();
        lines_ = std::move(lines);
    }
    if (lines_)
        haptics_ = std::make_unique<drivers::HapticPlayer>(
            *lines_, drivers::HapticOptions{.max_on_s = config_.haptics.max_on_s});
    output_ = std::make_unique<OutputStage>(speech_.get(), audio_.get(), haptics_.get(), log_);

    if (config_.detector.model != "none") {
        const auto manifest = detect::load_manifest(config_.detector.manifest);
        detect::DetectorOptions options;
        options.classes = detect::walker_classes();
        detector_ = std::make_unique<detect::Detector>(detect::find_model(manifest, config_.detector.model),
                                                       config_.detector.dir, options);
        log_ << "daemon: obstacle detector " << config_.detector.model << " at " << config_.detector.rate_hz
             << " Hz" << std::endl;
    }
    if (!config_.events_out.empty()) {
        events_.open(config_.events_out, std::ios::app);
        if (!events_)
            throw Error(config_.events_out + ": cannot write the events file");
    }

    // The camera: a V4L2 device kept connected, or a replay (also settable from the control socket).
    if (config_.camera.source == "v4l2") {
        // Colour only when a detector will use it (tracking needs grey alone).
        drivers::V4l2Settings v4l2{config_.camera.device,
                                   camera_.camera.width(),
                                   camera_.camera.height(),
                                   camera_.fps > 0 ? camera_.fps : 30,
                                   4,
                                   detector_ != nullptr};
        source_ = std::make_unique<drivers::ReconnectingCamera>(
            [v4l2] { return std::make_unique<drivers::V4l2Camera>(v4l2); }, config_.camera.retry_s,
            [this](drivers::CameraLink link, const std::string& message) {
                log_ << "camera: " << message << std::endl;
                enqueue("camera", link == drivers::CameraLink::connected ? "connected" : "disconnected");
            });
    } else if (!config_.camera.replay.empty()) {
        pending_replay_ = config_.camera.replay;
    }
    replay_fast_ = config_.camera.source == "replay" && !config_.camera.real_time;

    if (config_.buttons.backend == "hid") {
        drivers::HidSettings hid{config_.buttons.vendor_id, config_.buttons.product_id, {}, 2.0};
        for (const auto& [name, bit] : config_.buttons.layout)
            hid.buttons.push_back({name, bit.byte, bit.mask});
        buttons_ =
            std::make_unique<drivers::HidButtons>(hid, [this](bool connected, const std::string& message) {
                log_ << "buttons: " << message << std::endl;
                if (!connected)
                    enqueue("say", "Buttons not connected.");
            });
        buttons_thread_ = std::thread([this] {
            while (!stop_.load()) {
                for (const auto& e : buttons_->poll(50)) {
                    std::lock_guard lock(gestures_mutex_);
                    gestures_.edge(e.button, e.down,
                                   std::chrono::duration<double>(Clock::now() - start_time_).count());
                }
            }
        });
    }

    for (const auto& p : kWarmPrompts)
        speech_->warm(p);
    capture_beat_ = pipeline_beat_ = now_ms();
    capture_thread_ = std::thread([this] { capture_loop(); });
    pipeline_thread_ = std::thread([this] { pipeline_loop(); });
    if (detector_)
        detector_thread_ = std::thread([this] { detector_loop(); });

    // Resume what the user was doing (never a recording: that walk is gone).
    enqueue("say", "Blind nav ready.");
    if (state_.mode == "navigate" || state_.mode == "verify")
        enqueue(state_.mode);
}

Daemon::~Daemon() {
    stop_.store(true);
    for (std::thread* t : {&capture_thread_, &pipeline_thread_, &detector_thread_, &buttons_thread_}) {
        if (t->joinable())
            t->join();
    }
    // The pipeline thread is gone: this thread may end the session (a recording is saved here).
    try {
        end_session();
        persist();
    } catch (const std::exception& e) {
        log_ << "daemon: on stopping: " << e.what() << std::endl;
    }
    log_ << "daemon: stats " << status_json().dump() << std::endl;
    // Let the last words be heard (a saved map, a verdict), a few seconds at most.
    const auto deadline = Clock::now() + std::chrono::seconds(4);
    while (Clock::now() < deadline && (audio_->playing() || output_->spoken() < announced_))
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
}

void Daemon::enqueue(std::string name, std::string arg) {
    std::lock_guard lock(actions_mutex_);
    actions_.push_back({std::move(name), std::move(arg)});
    actions_queued_.fetch_add(1);
}

void Daemon::wait_idle_queue() const {
    const auto target = actions_queued_.load();
    while (actions_done_.load() < target && !stop_.load())
        std::this_thread::sleep_for(std::chrono::milliseconds(5));
}

void Daemon::announce(Announcement a) {
    if (a.kind != "status" && a.kind != "repeat")
        last_announcement_ = a;
    if (events_) {
        nlohmann::ordered_json j{{"type", "announce"}, {"t", a.t},          {"kind", a.kind},
                                 {"text", a.text},     {"mode", mode_},     {"priority", a.priority},
                                 {"earcon", a.earcon}, {"haptic", a.haptic}};
        events_ << j.dump() << "\n";
        events_.flush();
    }
    ++announced_;
    if (!output_->submit(std::move(a)))
        log_ << "daemon: output ring full, an announcement was dropped" << std::endl;
}

void Daemon::capture_loop() {
    std::unique_ptr<drivers::FrameSource> source;
    while (!stop_.load()) {
        capture_beat_ = now_ms();
        {
            std::lock_guard lock(source_mutex_);
            if (!pending_replay_.empty()) {
                try {
                    source_ = std::make_unique<drivers::ReplaySource>(
                        drivers::ReplaySettings{pending_replay_, camera_.fps > 0 ? camera_.fps : 30,
                                                config_.camera.real_time, detector_ != nullptr});
                    source_state_ = "streaming";
                } catch (const Error& e) {
                    log_ << "camera: " << e.what() << std::endl;
                    source_state_ = "error";
                }
                pending_replay_.clear();
            }
            source = std::move(source_);
        }
        if (!source) {
            std::this_thread::sleep_for(std::chrono::milliseconds(20));
            continue;
        }
        drivers::CaptureResult r = source->next();
        bool keep = true;
        if (r.status == drivers::SourceStatus::frame) {
            if (r.frame.grey.cols != camera_.camera.width() || r.frame.grey.rows != camera_.camera.height()) {
                log_ << "camera: frame of " << r.frame.grey.cols << "x" << r.frame.grey.rows
                     << " but the calibration is " << camera_.camera.width() << "x" << camera_.camera.height()
                     << "; frame ignored" << std::endl;
            } else {
                // A replay taken as fast as possible waits for room (nothing dropped); a live camera
                // does not wait: the oldest frame makes room.
                while (replay_fast_ && frames_.size_approx() >= frames_.capacity() - 1 && !stop_.load())
                    std::this_thread::sleep_for(std::chrono::microseconds(500));
                frames_.push({std::move(r.frame.grey), r.frame.t, Clock::now(), std::move(r.frame.bgr)});
                captured_.fetch_add(1);
            }
        } else if (r.status == drivers::SourceStatus::ended ||
                   r.status == drivers::SourceStatus::disconnected) {
            log_ << "camera: " << r.message << std::endl;
            keep = false;
        }
        std::lock_guard lock(source_mutex_);
        if (keep && !source_ && pending_replay_.empty())
            source_ = std::move(source);  // still ours (not replaced meanwhile)
        else if (!keep && !source_)
            source_state_ = r.status == drivers::SourceStatus::ended ? "ended" : "failed";
    }
}

void Daemon::detector_loop() {
    while (!stop_.load()) {
        auto f = detect_in_.pop_newest();
        if (!f) {
            std::this_thread::sleep_for(std::chrono::milliseconds(2));
            continue;
        }
        const auto start = Clock::now();
        DetectionBatch batch;
        batch.t = f->t;
        try {
            for (const auto& d : detector_->detect(f->bgr.empty() ? f->grey : f->bgr))
                batch.objects.push_back({d.label, d.score, {d.box.x, d.box.y, d.box.width, d.box.height}});
        } catch (const std::exception& e) {
            log_ << "detector: " << e.what() << std::endl;
            continue;
        }
        detect_ms_.add(std::chrono::duration<double, std::milli>(Clock::now() - start).count());
        detections_run_.fetch_add(1);
        detect_out_.push(std::move(batch));
    }
}

void Daemon::pipeline_loop() {
    std::uint64_t since_status = 0;
    update_status();
    while (!stop_.load()) {
        pipeline_beat_ = now_ms();
        std::deque<Action> todo;
        {
            std::lock_guard lock(actions_mutex_);
            todo.swap(actions_);
        }
        for (const Action& a : todo) {
            try {
                run_action(a);
            } catch (const std::exception& e) {
                log_ << "daemon: action " << a.name << ": " << e.what() << std::endl;
                announce(say("error", "That did not work.", kUrgentPriority, "error", "long"));
            }
            actions_done_.fetch_add(1);
        }
        if (!todo.empty())
            update_status();
        // A live camera: the newest frame (older ones are stale, dropped and counted). A replay taken
        // as fast as possible: every frame in order.
        std::optional<PipelineFrame> f = replay_fast_ ? frames_.pop() : frames_.pop_newest();
        if (!f) {
            std::this_thread::sleep_for(std::chrono::milliseconds(1));
            continue;
        }
        processed_.fetch_add(1);
        if (!session_)
            continue;  // idle: frames pass unused
        if (auto d = detect_out_.pop_newest()) {
            latest_detections_ = std::move(*d);
            fresh_detections_ = true;
        }
        if (detector_ && session_->wants_detections() && Clock::now() >= next_detection_) {
            detect_in_.push(*f);
            // A fixed cadence (not "now + period", which loses up to a frame period every time).
            const auto period = std::chrono::microseconds(static_cast<long>(1e6 / config_.detector.rate_hz));
            next_detection_ = std::max(next_detection_ + period, Clock::now() - period);
        }
        std::optional<Announcement> a;
        try {
            a = session_->process(f->grey, f->t, fresh_detections_ ? &latest_detections_ : nullptr,
                                  events_.is_open() ? &events_ : nullptr);
        } catch (const std::exception& e) {
            // A failing frame must not take the daemon down; the user hears that guidance stopped.
            log_ << "daemon: " << session_->mode() << ": " << e.what() << std::endl;
            session_.reset();
            mode_ = "idle";
            a = say("error", "Guidance stopped after an error.", kUrgentPriority, "error", "long");
        }
        fresh_detections_ = false;
        capture_to_processed_.add(
            std::chrono::duration<double, std::milli>(Clock::now() - f->captured).count());
        if (a) {
            a->captured = f->captured;
            announce(std::move(*a));
        }
        if (++since_status >= 10) {
            since_status = 0;
            update_status();
        }
    }
}

std::string Daemon::chosen_map() {
    const auto maps = store_.list();
    if (maps.empty())
        return {};
    if (std::find(maps.begin(), maps.end(), state_.map) == maps.end())
        state_.map = maps.front();
    return state_.map;
}

void Daemon::end_session() {
    if (!session_)
        return;
    log_ << "daemon: ending " << session_->mode() << " after " << session_->frames() << " frames"
         << std::endl;
    // Finishing a recording adjusts the whole map: seconds (7-8 for an 810-frame route,
    // bench_record.py) in which the helper would otherwise hear nothing.
    if (std::string_view(session_->mode()) == "record")
        announce(say("map", "Saving the map.", kInfoPriority, "mode", "short"));
    std::optional<Announcement> a = session_->finish();
    session_.reset();
    if (a)
        announce(std::move(*a));
}

void Daemon::start_mode(const std::string& mode) {
    end_session();
    mode_ = "idle";
    if (mode == "idle") {
        announce(say("mode", "Stopped."));
        persist();
        return;
    }
    if (mode == "record") {
        const std::string name = store_.next_free_name();
        session_ = make_record_session(camera_, store_, name, config_.guidance, replay_fast_.load());
        mode_ = mode;
        announce(say("mode", "Recording " + spoken_name(name) + ". Walk slowly."));
        return;  // a recording is never resumed after a restart: not persisted
    }
    const std::string map = chosen_map();
    if (map.empty()) {
        announce(say("mode", "No maps yet. Record a route first.", kInfoPriority, "error", "long"));
        return;
    }
    try {
        if (mode == "verify")
            session_ = make_verify_session(camera_, store_, map, config_.guidance);
        else
            session_ = make_navigate_session(camera_, store_, map, config_.guidance, state_.reverse,
                                             detector_ != nullptr);
    } catch (const Error& e) {
        log_ << "daemon: " << mode << " " << map << ": " << e.what() << std::endl;
        announce(
            say("error", "Map " + spoken_name(map) + " cannot be used.", kUrgentPriority, "error", "long"));
        return;
    }
    mode_ = mode;
    state_.mode = mode;
    persist();
    const std::string note = session_->start_note();
    announce(say("mode", (mode == "verify" ? "Verifying " : "Navigating ") + spoken_name(map) +
                             (mode == "navigate" && state_.reverse ? ", reversed." : ".") +
                             (note.empty() ? "" : " " + note)));
}

void Daemon::run_action(const Action& a) {
    log_ << "daemon: action " << a.name << (a.arg.empty() ? "" : " " + a.arg) << std::endl;
    if (a.name == "record" || a.name == "verify" || a.name == "navigate" || a.name == "idle") {
        start_mode(a.name);
    } else if (a.name == "stop") {
        state_.mode = "idle";
        start_mode("idle");
    } else if (a.name == "next_mode") {
        auto it = std::find(kModeCycle.begin(), kModeCycle.end(), mode_);
        const std::size_t next =
            it == kModeCycle.end() ? 0 : static_cast<std::size_t>(it - kModeCycle.begin()) + 1;
        start_mode(kModeCycle[next % kModeCycle.size()]);
    } else if (a.name == "repeat") {
        std::optional<Announcement> r = session_ ? session_->repeat_last() : std::nullopt;
        if (!r)
            r = last_announcement_;
        if (r) {
            r->kind = "repeat";
            announce(std::move(*r));
        }
    } else if (a.name == "status") {
        std::string text = session_ ? session_->status() : "Idle.";
        const auto maps = store_.list();
        if (!session_)
            text += " " + std::to_string(maps.size()) + (maps.size() == 1 ? " map." : " maps.") +
                    (chosen_map().empty() ? "" : " Chosen: " + spoken_name(chosen_map()) + ".");
        announce(say("status", text));
    } else if (a.name == "next_map" || a.name == "map") {
        const auto maps = store_.list();
        if (maps.empty()) {
            announce(say("map", "No maps yet.", kInfoPriority, "error", "long"));
            return;
        }
        if (a.name == "map") {
            if (!store_.contains(a.arg)) {
                announce(say("map", "No such map.", kInfoPriority, "error", "long"));
                return;
            }
            state_.map = a.arg;
        } else {
            auto it = std::find(maps.begin(), maps.end(), chosen_map());
            state_.map = (it == maps.end() || it + 1 == maps.end()) ? maps.front() : *(it + 1);
        }
        persist();
        if (mode_ == "navigate" || mode_ == "verify")
            start_mode(mode_);
        else
            announce(say("map", "Map " + spoken_name(state_.map) + "."));
    } else if (a.name == "reverse") {
        state_.reverse = !state_.reverse;
        persist();
        if (mode_ == "navigate")
            start_mode("navigate");
        else
            announce(say("map", state_.reverse ? "Reverse direction." : "Forward direction."));
    } else if (a.name == "replay") {
        // A new sequence restarts the mode that has already seen frames (time starts again).
        {
            std::lock_guard lock(source_mutex_);
            source_.reset();
            pending_replay_ = a.arg;
            source_state_ = "opening";
        }
        while (frames_.pop()) {
        }
        if (session_ && session_->frames() > 0)
            start_mode(mode_);
    } else if (a.name == "camera") {
        if (a.arg == "connected")
            announce(say("camera", "Camera connected."));
        else
            announce(say("camera", "Camera disconnected. Stop and wait.", kUrgentPriority, "lost", "long"));
    } else if (a.name == "say") {
        announce(say("info", a.arg));
    } else {
        throw Error("unknown action " + a.name);
    }
}

void Daemon::persist() {
    try {
        save_state(config_.state_file, state_);
    } catch (const std::exception& e) {
        log_ << "daemon: cannot save the state: " << e.what() << std::endl;
    }
}

void Daemon::update_status() {
    nlohmann::json s{{"mode", mode_}, {"map", state_.map}, {"reverse", state_.reverse}};
    if (session_)
        s["session"] = session_->status_json();
    std::lock_guard lock(status_mutex_);
    status_ = std::move(s);
}

nlohmann::json Daemon::status_json() const {
    nlohmann::json s;
    {
        std::lock_guard lock(status_mutex_);
        s = status_;
    }
    {
        std::lock_guard lock(source_mutex_);
        s["source"] = source_state_;
    }
    s["frames"] = {{"captured", captured_.load()},
                   {"processed", processed_.load()},
                   {"dropped_capture", frames_.dropped()},
                   {"dropped_output", output_->dropped()}};
    s["latency"] = {{"capture_to_processed", capture_to_processed_.summary()},
                    {"capture_to_cue", output_->capture_to_cue().summary()}};
    if (detector_)
        s["detector"] = {{"runs", detections_run_.load()}, {"ms", detect_ms_.summary()}};
    s["spoken"] = output_->spoken();
    s["audio"] = {{"frames_written", audio_->frames_written()},
                  {"dropped", audio_->dropped()},
                  {"device_failed", audio_->device_failed()}};
    if (in_process_lines_) {
        std::size_t pulses = 0;
        for (const auto& c : in_process_lines_->changes())
            pulses += c.on;
        s["haptics"] = {{"pulses", pulses},
                        {"on", in_process_lines_->is_on(0) || in_process_lines_->is_on(1)}};
    }
    s["maps"] = store_.list();
    s["actions_pending"] = actions_queued_.load() - actions_done_.load();
    return s;
}

void Daemon::on_gesture(const drivers::ButtonGesture& g) {
    const auto b = config_.buttons.actions.find(g.button);
    if (b == config_.buttons.actions.end())
        return;
    const auto a = b->second.find(drivers::to_string(g.gesture));
    if (a != b->second.end())
        enqueue(a->second);
}

std::string Daemon::handle_command(const std::string& line) {
    std::istringstream in(line);
    std::string verb;
    in >> verb;
    std::string rest;
    std::getline(in >> std::ws, rest);
    if (verb == "status")
        return status_json().dump();
    if (verb == "action") {
        std::istringstream r(rest);
        std::string name, arg;
        r >> name;
        std::getline(r >> std::ws, arg);
        if (std::find(known_actions().begin(), known_actions().end(), name) == known_actions().end() &&
            name != "map")
            return "error unknown action '" + name + "'";
        enqueue(name, arg);
        return "ok";
    }
    if (verb == "button") {  // "button NAME down|up": a raw edge, through the gesture detector
        std::istringstream r(rest);
        std::string name, edge;
        r >> name >> edge;
        if (edge != "down" && edge != "up")
            return "error usage: button NAME down|up";
        std::lock_guard lock(gestures_mutex_);
        gestures_.edge(name, edge == "down",
                       std::chrono::duration<double>(Clock::now() - start_time_).count());
        return "ok";
    }
    if (verb == "replay") {
        if (config_.camera.source != "replay")
            return "error the camera is not a replay source";
        if (!std::filesystem::exists(rest))
            return "error no such sequence: " + rest;
        enqueue("replay", rest);
        return "ok";
    }
    if (verb == "sync") {  // waits until every queued action has run
        wait_idle_queue();
        return "ok";
    }
    if (verb == "quit") {
        quit_.store(true);
        return "ok";
    }
    return "error unknown command '" + verb +
           "' (status, action NAME [ARG], button NAME down|up, replay PATH, sync, quit)";
}

void Daemon::check_usb() {
    const std::filesystem::path folder =
        std::filesystem::path(config_.maps.usb_mount) / config_.maps.usb_folder;
    std::error_code ec;
    const auto st = std::filesystem::symlink_status(folder, ec);
    const bool present = !ec && std::filesystem::is_directory(st);
    if (present && !usb_present_) {
        log_ << "usb: maps folder " << folder << " appeared" << std::endl;
        const ImportResult r = store_.import_from(folder.string());
        for (const auto& [file, why] : r.refused)
            log_ << "usb: refused " << file << ": " << why << std::endl;
        std::string text;
        if (!r.imported.empty())
            text += std::to_string(r.imported.size()) +
                    (r.imported.size() == 1 ? " map loaded." : " maps loaded.");
        if (!r.refused.empty())
            text += (text.empty() ? "" : " ") + std::to_string(r.refused.size()) +
                    (r.refused.size() == 1 ? " map refused." : " maps refused.");
        try {
            const auto copied = store_.export_to((folder / "from-device").string());
            if (!copied.empty())
                log_ << "usb: exported " << copied.size() << " maps" << std::endl;
        } catch (const std::exception& e) {
            log_ << "usb: export failed: " << e.what() << std::endl;
        }
        if (text.empty())
            text = "No new maps on the USB stick.";
        enqueue("say", text);
    }
    usb_present_ = present;
}

void Daemon::tick() {
    std::vector<drivers::ButtonGesture> gestures;
    {
        std::lock_guard lock(gestures_mutex_);
        gestures = gestures_.poll(std::chrono::duration<double>(Clock::now() - start_time_).count());
    }
    for (const auto& g : gestures) {
        log_ << "buttons: " << g.button << " " << drivers::to_string(g.gesture) << std::endl;
        on_gesture(g);
    }
    if (Clock::now() >= next_usb_check_) {
        next_usb_check_ =
            Clock::now() + std::chrono::milliseconds(static_cast<int>(config_.maps.usb_poll_s * 1000));
        check_usb();
    }
}

bool Daemon::healthy() const {
    // The pipeline may be saving a map for a few seconds; anything longer is a hang.
    const auto now = now_ms();
    return now - capture_beat_.load() < 15000 && now - pipeline_beat_.load() < 15000;
}

}  // namespace blindnav::daemon
