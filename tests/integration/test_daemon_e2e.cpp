// The daemon end to end, as the glasses run it but with a replayed camera: scripted button presses
// and control-socket actions take it through record, verify and navigate on a synthetic route; the
// test checks the announcements, the map it saved, the audio it played (an ALSA PCM of type file),
// the vibrations (in-process GPIO lines), USB map import, restart with the saved state, and a bad
// configuration.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <exception>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <thread>

#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <nlohmann/json.hpp>

#include "core/mapfile/map_file.hpp"
#include "drivers/buttons/control_socket.hpp"
#include "tests/support/test_support.hpp"

extern char** environ;

namespace blindnav {
namespace {

namespace fs = std::filesystem;
using namespace std::chrono_literals;
using nlohmann::json;

class DaemonProcess {
  public:
    DaemonProcess(const std::string& config, const std::string& log, const std::string& socket)
        : socket_(socket), log_(log) {
        posix_spawn_file_actions_t actions;
        posix_spawn_file_actions_init(&actions);
        posix_spawn_file_actions_addopen(&actions, 1, log.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
        posix_spawn_file_actions_adddup2(&actions, 1, 2);
        std::string exe = BLINDNAVD_EXE, flag = "--config", cfg = config;
        char* argv[] = {exe.data(), flag.data(), cfg.data(), nullptr};
        if (posix_spawn(&pid_, exe.c_str(), &actions, nullptr, argv, environ) != 0)
            pid_ = -1;
        posix_spawn_file_actions_destroy(&actions);
    }
    ~DaemonProcess() {
        // A failed run shows what the daemon said (a sanitizer report, an error) before it is gone.
        if (::testing::Test::HasFailure() || std::uncaught_exceptions() > 0)
            std::cerr << "---- daemon log " << log_ << ":\n" << test::read_file(log_) << "----\n";
        if (pid_ > 0) {
            kill(pid_, SIGKILL);
            waitpid(pid_, nullptr, 0);
        }
    }
    bool wait_ready(std::chrono::seconds limit = 30s) const {
        const auto end = std::chrono::steady_clock::now() + limit;
        while (std::chrono::steady_clock::now() < end) {
            try {
                drivers::send_control_command(socket_, "status");
                return true;
            } catch (const std::exception&) {
                std::this_thread::sleep_for(50ms);
            }
        }
        return false;
    }
    std::string command(const std::string& line) const {
        return drivers::send_control_command(socket_, line, 30000);
    }
    json status() const { return json::parse(command("status")); }
    // Waits for the process to end; its exit code, or -1 after the time limit.
    int wait_exit(std::chrono::seconds limit = 60s) {
        const auto end = std::chrono::steady_clock::now() + limit;
        while (std::chrono::steady_clock::now() < end) {
            int status = 0;
            if (waitpid(pid_, &status, WNOHANG) == pid_) {
                pid_ = -1;
                return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
            }
            std::this_thread::sleep_for(50ms);
        }
        return -1;
    }

  private:
    std::string socket_, log_;
    pid_t pid_ = -1;
};

std::vector<json> read_events(const std::string& path) {
    std::vector<json> events;
    std::ifstream in(path);
    std::string line;
    while (std::getline(in, line)) {
        if (!line.empty())
            events.push_back(json::parse(line));
    }
    return events;
}

std::vector<std::string> announced(const std::vector<json>& events) {
    std::vector<std::string> texts;
    for (const auto& e : events) {
        if (e.at("type") == "announce")
            texts.push_back(e.at("text").get<std::string>());
    }
    return texts;
}

bool any_contains(const std::vector<std::string>& texts, const std::string& part) {
    for (const auto& t : texts) {
        if (t.find(part) != std::string::npos)
            return true;
    }
    return false;
}

template <typename Pred>
bool wait_for(Pred pred, std::chrono::seconds limit) {
    const auto end = std::chrono::steady_clock::now() + limit;
    while (std::chrono::steady_clock::now() < end) {
        if (pred())
            return true;
        std::this_thread::sleep_for(100ms);
    }
    return false;
}

// The replay has run to its end and every frame went through the mode's session.
bool replay_done(const DaemonProcess& d) {
    const json s = d.status();
    return s.at("source") == "ended" && s.at("frames").at("processed") == s.at("frames").at("captured") &&
           s.at("actions_pending") == 0;
}

void press(const DaemonProcess& d, const std::string& button, std::chrono::milliseconds hold = 100ms) {
    ASSERT_EQ(d.command("button " + button + " down"), "ok");
    std::this_thread::sleep_for(hold);
    ASSERT_EQ(d.command("button " + button + " up"), "ok");
    std::this_thread::sleep_for(500ms);  // past the double-press window
    ASSERT_EQ(d.command("sync"), "ok");
}

class DaemonEndToEnd : public ::testing::Test {
  protected:
    static void SetUpTestSuite() {
        dir_ = new test::TempDir();
        const auto sim = test::run_command(
            std::string(BLINDNAV_EXE) + " sim --route L --seed 3 --out " + dir_->file("L"), true);
        ASSERT_EQ(sim.exit_code, 0) << sim.out;
        fs::create_directories(dir_->file("usb"));
        std::ofstream(dir_->file("blindnavd.yaml")) << R"(camera:
  source: replay
  calibration: L/record/camera.yaml
  real_time: false
maps:
  store: store
  usb_mount: usb
  usb_poll_s: 0.2
haptics:
  backend: in_process
audio:
  device: blindnav_wav
  alsa_config: |
    pcm.blindnav_wav { type file slave.pcm "null" file ")" +
                                                           dir_->file("audio.wav") + R"(" format "wav" }
state_file: state.json
control_socket: control.sock
events_out: events.jsonl
)";
    }
    static void TearDownTestSuite() { delete dir_; }
    static test::TempDir* dir_;
};
test::TempDir* DaemonEndToEnd::dir_ = nullptr;

TEST_F(DaemonEndToEnd, RecordVerifyNavigateWithButtons) {
    const std::string events_path = dir_->file("events.jsonl");
    {
        DaemonProcess d(dir_->file("blindnavd.yaml"), dir_->file("daemon.log"), dir_->file("control.sock"));
        ASSERT_TRUE(d.wait_ready()) << test::read_file(dir_->file("daemon.log"));
        EXPECT_EQ(d.status().at("mode"), "idle");

        // The mode button with no map yet: navigate is refused in words.
        press(d, "mode");
        EXPECT_TRUE(any_contains(announced(read_events(events_path)), "No maps yet"));

        // Record the helper's walk.
        ASSERT_EQ(d.command("action record"), "ok");
        ASSERT_EQ(d.command("replay " + dir_->file("L/record")), "ok");
        ASSERT_TRUE(wait_for([&] { return replay_done(d); }, 300s)) << d.command("status");
        EXPECT_EQ(d.status().at("session").at("mode"), "record");
        // A long press of the mode button stops: the recording is saved.
        press(d, "mode", 1200ms);
        ASSERT_TRUE(wait_for([&] { return d.status().at("maps").size() == 1; }, 60s));
        EXPECT_EQ(d.status().at("mode"), "idle");
        const auto after_record = announced(read_events(events_path));
        EXPECT_TRUE(any_contains(after_record, "Recording route 1"));
        EXPECT_TRUE(any_contains(after_record, "route 1 saved"));
        // A replay without a clock paces tracking by mapping: the clean walk is never lost, however
        // loaded the machine (unpaced, 2 of 7 runs lost the corner and saved a map with a gap).
        EXPECT_FALSE(any_contains(after_record, "Tracking lost"));
        EXPECT_FALSE(any_contains(after_record, "gap"));
        // Said at once when the recording stops, before the map's adjustment and saving.
        const auto saving = std::find(after_record.begin(), after_record.end(), "Saving the map.");
        const auto saved = std::find_if(after_record.begin(), after_record.end(), [](const std::string& s) {
            return s.find("route 1 saved") != std::string::npos;
        });
        EXPECT_LT(saving - after_record.begin(), saved - after_record.begin());
        const auto map = mapfile::load(dir_->file("store/route-1.map"));  // a valid map file
        EXPECT_GT(map.map->keyframe_count(), 10u);

        // Verify it with the user's walk.
        ASSERT_EQ(d.command("action verify"), "ok");
        ASSERT_EQ(d.command("replay " + dir_->file("L/navigate")), "ok");
        ASSERT_TRUE(wait_for([&] { return replay_done(d); }, 300s));
        EXPECT_TRUE(d.status().at("session").at("usable").get<bool>()) << d.command("status");
        ASSERT_EQ(d.command("action stop"), "ok");
        ASSERT_EQ(d.command("sync"), "ok");
        EXPECT_TRUE(any_contains(announced(read_events(events_path)), "Map route 1 is usable"));

        // Navigate it.
        ASSERT_EQ(d.command("action navigate"), "ok");
        ASSERT_EQ(d.command("replay " + dir_->file("L/navigate")), "ok");
        ASSERT_TRUE(wait_for([&] { return replay_done(d); }, 300s));
        const json s = d.status();
        EXPECT_EQ(s.at("session").at("mode"), "navigate");
        EXPECT_TRUE(s.at("session").at("arrived").get<bool>());
        EXPECT_EQ(s.at("frames").at("dropped_capture"), 0);  // a replay taken as fast as consumed
        EXPECT_GT(s.at("haptics").at("pulses").get<int>(), 5);
        // The last pattern ("arrived") ends, and no motor is left on.
        EXPECT_TRUE(wait_for([&] { return !d.status().at("haptics").at("on").get<bool>(); }, 3s));
        // "repeat" (a press of the main button) says the last cue again.
        press(d, "main");
        const auto events = read_events(events_path);
        ASSERT_FALSE(events.empty());
        EXPECT_EQ(events.back().at("kind"), "repeat");
        EXPECT_EQ(events.back().at("text"), "You have arrived");

        // The technician's USB stick: one good map, one damaged.
        // Prepared beside the mount point and moved in at once, as a mounted stick appears.
        fs::create_directories(dir_->file("stick"));
        fs::copy_file(dir_->file("store/route-1.map"), dir_->file("stick/Park Loop.map"));
        std::string damaged = test::read_file(dir_->file("store/route-1.map"));
        damaged[damaged.size() / 3] ^= 0x10;
        std::ofstream(dir_->file("stick/damaged.map"), std::ios::binary) << damaged;
        fs::rename(dir_->file("stick"), dir_->file("usb/blindnav-maps"));
        ASSERT_TRUE(wait_for([&] { return d.status().at("maps").size() == 2; }, 30s)) << d.command("status");
        ASSERT_TRUE(wait_for(
            [&] { return any_contains(announced(read_events(events_path)), "1 map refused"); }, 10s));
        EXPECT_TRUE(any_contains(announced(read_events(events_path)), "1 map loaded"));
        EXPECT_TRUE(fs::exists(dir_->file("usb/blindnav-maps/from-device/route-1.map")));
        EXPECT_FALSE(fs::exists(dir_->file("store/damaged.map")));

        EXPECT_EQ(d.command("frobnicate"),
                  std::string("error unknown command 'frobnicate' (status, action NAME [ARG], "
                              "button NAME down|up, replay PATH, sync, quit)"));
        EXPECT_EQ(d.command("quit"), "ok");
        EXPECT_EQ(d.wait_exit(), 0);
    }

    // What the walk gave: per-frame guidance mostly localized, the route's cues in order.
    const auto events = read_events(events_path);
    std::size_t frames = 0, localized = 0;
    std::vector<std::string> cue_kinds;
    for (const auto& e : events) {
        if (e.at("type") == "frame") {
            ++frames;
            localized += e.at("state") == "localized";
        } else if (e.at("type") == "cue") {
            cue_kinds.push_back(e.at("kind").get<std::string>());
        }
    }
    // Every image of the walk gave a frame event (a replay is taken as fast as it is consumed).
    std::size_t images = 0;
    for (const auto& entry : std::filesystem::directory_iterator(dir_->file("L/navigate/rgb")))
        images += entry.path().extension() == ".png";
    EXPECT_GT(images, 300u);
    EXPECT_EQ(frames, images);
    EXPECT_GE(localized, 0.95 * static_cast<double>(frames));
    for (const char* kind : {"turn", "off_route", "back_on_route", "arrived"})
        EXPECT_NE(std::find(cue_kinds.begin(), cue_kinds.end(), kind), cue_kinds.end()) << kind;

    // The audio that played: stereo, as long as the daemon ran, with speech in it and panned cues
    // ("Turn right" and "Off route, go right" come from the right).
    const test::Wav w = test::read_wav(dir_->file("audio.wav"));
    ASSERT_EQ(w.channels, 2);
    ASSERT_GT(w.rate, 0);
    std::size_t loud_windows = 0, right_windows = 0, centre_windows = 0;
    const std::size_t window = static_cast<std::size_t>(w.rate) / 20;
    for (std::size_t start = 0; 2 * (start + window) <= w.samples.size(); start += window) {
        double l = 0, r = 0;
        for (std::size_t i = start; i < start + window; ++i) {
            l += std::abs(w.samples[2 * i]);
            r += std::abs(w.samples[2 * i + 1]);
        }
        l /= static_cast<double>(window);
        r /= static_cast<double>(window);
        if (l + r < 200)
            continue;
        ++loud_windows;
        right_windows += r > 5 * l;
        centre_windows += std::abs(l - r) < 0.1 * (l + r);
    }
    EXPECT_GT(loud_windows, 40u);    // more than 2 s of sound
    EXPECT_GT(right_windows, 4u);    // right-panned cues
    EXPECT_GT(centre_windows, 20u);  // centred announcements

    // The state survived: a restart resumes navigation on the chosen map.
    const json state = json::parse(test::read_file(dir_->file("state.json")));
    EXPECT_EQ(state.at("mode"), "navigate");
    EXPECT_EQ(state.at("map"), "route-1");
    {
        DaemonProcess d(dir_->file("blindnavd.yaml"), dir_->file("daemon2.log"), dir_->file("control.sock"));
        ASSERT_TRUE(d.wait_ready());
        ASSERT_TRUE(wait_for([&] { return d.status().at("mode") == "navigate"; }, 20s));
        EXPECT_EQ(d.command("quit"), "ok");
        EXPECT_EQ(d.wait_exit(), 0);
    }
}

TEST_F(DaemonEndToEnd, BadConfigurationStopsWithAClearMessage) {
    std::ofstream(dir_->file("bad.yaml"))
        << "camera:\n  calibration: L/record/camera.yaml\nguidance:\n  eye_height_m: 7\n";
    const auto r =
        test::run_command(std::string(BLINDNAVD_EXE) + " --config " + dir_->file("bad.yaml"), true);
    EXPECT_EQ(r.exit_code, 2);
    EXPECT_NE(r.out.find("guidance.eye_height_m"), std::string::npos) << r.out;
    const auto ok = test::run_command(
        std::string(BLINDNAVD_EXE) + " --check-config --config " + dir_->file("blindnavd.yaml"), true);
    EXPECT_EQ(ok.exit_code, 0) << ok.out;
    const auto missing = test::run_command(std::string(BLINDNAVD_EXE) + " --config /nonexistent.yaml", true);
    EXPECT_EQ(missing.exit_code, 2);
    EXPECT_NE(missing.out.find("/nonexistent.yaml"), std::string::npos);
}

}  // namespace
}  // namespace blindnav
