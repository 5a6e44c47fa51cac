#pragma once
// blindnavd's configuration (YAML, config/blindnavd.yaml documents every key). Every value is
// checked when the file is read; an error names the file, the key and what is allowed, and the
// daemon does not start on a bad file rather than guide with a wrong value.

#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace blindnav::daemon {

struct CameraConfig {
    std::string source = "v4l2";  // v4l2 | replay
    std::string device = "/dev/video0";
    std::string calibration;  // camera YAML (ORB-SLAM or OpenCV form); required
    std::string replay;       // sequence for source: replay (may be set later by the control socket)
    bool real_time = true;    // replay paced by its timestamps; false: as fast as it is consumed
    double retry_s = 2.0;     // reopen a vanished camera this often
};

struct MapsConfig {
    std::string store = "/var/lib/blindnav/maps";
    std::string usb_mount = "/media/blindnav";  // where the USB volume is mounted (udev + systemd)
    std::string usb_folder = "blindnav-maps";   // the maps folder on it
    std::uintmax_t max_map_bytes = 64u << 20;
    double usb_poll_s = 2.0;
};

struct AudioConfig {
    std::string device = "default";
    int sample_rate = 22050;
    double volume = 0.9;
    std::string voice = "en";
    int words_per_minute = 190;
    std::string alsa_config;  // extra ALSA configuration text (e.g. a PCM of type file for tests)
};

struct HapticsConfig {
    std::string backend = "none";  // gpio | in_process | none
    std::string chip = "gpiochip0";
    std::vector<unsigned> lines;  // GPIO offsets: left motor, right motor
    double max_on_s = 0.5;
};

struct ButtonsConfig {
    std::string backend = "none";  // hid | none
    std::uint16_t vendor_id = 0, product_id = 0;
    struct Bit {
        std::size_t byte = 0;
        std::uint8_t mask = 1;
    };
    std::map<std::string, Bit> layout;                                  // button -> report bit
    std::map<std::string, std::map<std::string, std::string>> actions;  // button -> gesture -> action
    double long_press_s = 0.8, double_press_s = 0.35;
};

struct GuidanceConfig {
    double eye_height_m = 1.6;
    double off_route_m = 0.60, back_on_route_m = 0.45;
    double warn_distance_m = 2.5;
    std::string method = "heading";    // heading | paper
    std::string directions = "words";  // words | clock | degrees: how a turn is said
    double turn_ahead_m = 4.0;         // a route's turn is announced this far ahead
};

struct DetectorConfig {
    std::string model = "none";  // a manifest name, or none
    std::string dir;             // folder holding the model's files
    std::string manifest;        // models/manifest.json
    double rate_hz = 5;
    int threads = 1;
};

struct DaemonConfig {
    CameraConfig camera;
    MapsConfig maps;
    AudioConfig audio;
    HapticsConfig haptics;
    ButtonsConfig buttons;
    GuidanceConfig guidance;
    DetectorConfig detector;
    std::string state_file = "/var/lib/blindnav/state.json";
    std::string control_socket = "/run/blindnav/control.sock";
    std::string events_out;  // optional: every frame and cue as JSON lines
};

// The actions a button gesture or the control socket can trigger.
const std::vector<std::string>& known_actions();

// Throws blindnav::Error ("FILE: key: problem") on a missing file, bad YAML, unknown key, or a
// value out of range. Relative paths in the file are taken relative to the file's folder.
DaemonConfig load_config(const std::string& path);
DaemonConfig parse_config(const std::string& yaml_text, const std::string& origin,
                          const std::string& base_dir);

}  // namespace blindnav::daemon
