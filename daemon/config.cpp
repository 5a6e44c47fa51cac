#include "daemon/config.hpp"

#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

// yaml-cpp (Debian's libyaml-cpp): a maintained YAML parser with line numbers in its errors.
#include <yaml-cpp/yaml.h>

#include "core/common/error.hpp"

namespace blindnav::daemon {
namespace {

class Reader {
  public:
    Reader(std::string origin, std::string base) : origin_(std::move(origin)), base_(std::move(base)) {}

    [[noreturn]] void fail(const std::string& key, const std::string& what) const {
        throw Error(origin_ + ": " + key + ": " + what);
    }

    // A mapping's keys must all be known: a misspelt key must not be silently ignored.
    void only(const YAML::Node& node, const std::string& key, const std::set<std::string>& allowed) const {
        if (!node)
            return;
        if (!node.IsMap())
            fail(key, "must be a mapping");
        for (const auto& kv : node) {
            const auto k = kv.first.as<std::string>();
            if (!allowed.count(k))
                fail(key.empty() ? k : key + "." + k, "unknown key");
        }
    }

    template <typename T>
    void get(const YAML::Node& node, const std::string& key, const std::string& name, T* out) const {
        if (!node || !node[name])
            return;
        try {
            *out = node[name].as<T>();
        } catch (const YAML::Exception&) {
            fail(join(key, name), "has the wrong type");
        }
    }

    void range(const YAML::Node& node, const std::string& key, const std::string& name, double lo, double hi,
               double* out) const {
        get(node, key, name, out);
        if (!(*out >= lo && *out <= hi))
            fail(join(key, name),
                 "must be between " + number(lo) + " and " + number(hi) + " (is " + number(*out) + ")");
    }
    void range(const YAML::Node& node, const std::string& key, const std::string& name, int lo, int hi,
               int* out) const {
        get(node, key, name, out);
        if (*out < lo || *out > hi)
            fail(join(key, name), "must be between " + std::to_string(lo) + " and " + std::to_string(hi) +
                                      " (is " + std::to_string(*out) + ")");
    }
    void one_of(const YAML::Node& node, const std::string& key, const std::string& name,
                const std::set<std::string>& allowed, std::string* out) const {
        get(node, key, name, out);
        if (!allowed.count(*out)) {
            std::string list;
            for (const auto& a : allowed)
                list += (list.empty() ? "" : ", ") + a;
            fail(join(key, name), "must be one of " + list + " (is '" + *out + "')");
        }
    }
    void path(const YAML::Node& node, const std::string& key, const std::string& name,
              std::string* out) const {
        get(node, key, name, out);
        if (!out->empty() && std::filesystem::path(*out).is_relative())
            *out = (std::filesystem::path(base_) / *out).lexically_normal().string();
    }

  private:
    static std::string join(const std::string& key, const std::string& name) {
        return key.empty() ? name : key + "." + name;
    }
    static std::string number(double v) {
        std::ostringstream s;
        s << v;
        return s.str();
    }
    std::string origin_, base_;
};

}  // namespace

const std::vector<std::string>& known_actions() {
    static const std::vector<std::string> actions{"next_mode", "stop",   "repeat", "status",   "next_map",
                                                  "reverse",   "record", "verify", "navigate", "idle"};
    return actions;
}

DaemonConfig parse_config(const std::string& text, const std::string& origin, const std::string& base_dir) {
    YAML::Node root;
    try {
        root = YAML::Load(text);
    } catch (const YAML::Exception& e) {
        throw Error(origin + ": not valid YAML: " + e.what());
    }
    const Reader r(origin, base_dir);
    if (!root || root.IsNull())
        r.fail("(top)", "the file is empty");
    r.only(root, "",
           {"camera", "maps", "audio", "haptics", "buttons", "guidance", "detector", "state_file",
            "control_socket", "events_out"});
    DaemonConfig c;

    const YAML::Node cam = root["camera"];
    r.only(cam, "camera", {"source", "device", "calibration", "replay", "real_time", "retry_s"});
    r.one_of(cam, "camera", "source", {"v4l2", "replay"}, &c.camera.source);
    r.get(cam, "camera", "device", &c.camera.device);
    r.path(cam, "camera", "calibration", &c.camera.calibration);
    r.path(cam, "camera", "replay", &c.camera.replay);
    r.get(cam, "camera", "real_time", &c.camera.real_time);
    r.range(cam, "camera", "retry_s", 0.1, 60.0, &c.camera.retry_s);
    if (c.camera.calibration.empty())
        r.fail("camera.calibration", "is required (the camera YAML with the calibration)");
    if (!std::filesystem::is_regular_file(c.camera.calibration))
        r.fail("camera.calibration", "no such file: " + c.camera.calibration);

    const YAML::Node maps = root["maps"];
    r.only(maps, "maps", {"store", "usb_mount", "usb_folder", "max_map_bytes", "usb_poll_s"});
    r.path(maps, "maps", "store", &c.maps.store);
    r.path(maps, "maps", "usb_mount", &c.maps.usb_mount);
    r.get(maps, "maps", "usb_folder", &c.maps.usb_folder);
    r.get(maps, "maps", "max_map_bytes", &c.maps.max_map_bytes);
    r.range(maps, "maps", "usb_poll_s", 0.1, 60.0, &c.maps.usb_poll_s);
    if (c.maps.usb_folder.empty() || c.maps.usb_folder.find('/') != std::string::npos ||
        c.maps.usb_folder == "..")
        r.fail("maps.usb_folder", "must be a plain folder name");
    if (c.maps.max_map_bytes < 1024 || c.maps.max_map_bytes > (1ull << 32))
        r.fail("maps.max_map_bytes", "must be between 1 KiB and 4 GiB");

    const YAML::Node audio = root["audio"];
    r.only(audio, "audio", {"device", "sample_rate", "volume", "voice", "words_per_minute", "alsa_config"});
    r.get(audio, "audio", "device", &c.audio.device);
    r.range(audio, "audio", "sample_rate", 8000, 48000, &c.audio.sample_rate);
    r.range(audio, "audio", "volume", 0.0, 1.0, &c.audio.volume);
    r.get(audio, "audio", "voice", &c.audio.voice);
    r.range(audio, "audio", "words_per_minute", 80, 450, &c.audio.words_per_minute);
    r.get(audio, "audio", "alsa_config", &c.audio.alsa_config);

    const YAML::Node hap = root["haptics"];
    r.only(hap, "haptics", {"backend", "chip", "lines", "max_on_s"});
    r.one_of(hap, "haptics", "backend", {"gpio", "in_process", "none"}, &c.haptics.backend);
    r.get(hap, "haptics", "chip", &c.haptics.chip);
    r.get(hap, "haptics", "lines", &c.haptics.lines);
    r.range(hap, "haptics", "max_on_s", 0.05, 2.0, &c.haptics.max_on_s);
    if (c.haptics.backend == "gpio" && c.haptics.lines.size() != 2)
        r.fail("haptics.lines", "needs two GPIO line numbers: left motor, right motor");

    const YAML::Node btn = root["buttons"];
    r.only(btn, "buttons",
           {"backend", "vendor_id", "product_id", "layout", "actions", "long_press_s", "double_press_s"});
    r.one_of(btn, "buttons", "backend", {"hid", "none"}, &c.buttons.backend);
    int vid = 0, pid = 0;
    r.range(btn, "buttons", "vendor_id", 0, 0xffff, &vid);
    r.range(btn, "buttons", "product_id", 0, 0xffff, &pid);
    c.buttons.vendor_id = static_cast<std::uint16_t>(vid);
    c.buttons.product_id = static_cast<std::uint16_t>(pid);
    r.range(btn, "buttons", "long_press_s", 0.3, 3.0, &c.buttons.long_press_s);
    r.range(btn, "buttons", "double_press_s", 0.1, 1.0, &c.buttons.double_press_s);
    if (btn && btn["layout"]) {
        if (!btn["layout"].IsMap())
            r.fail("buttons.layout", "must be a mapping of button names");
        for (const auto& kv : btn["layout"]) {
            const auto name = kv.first.as<std::string>();
            const std::string key = "buttons.layout." + name;
            r.only(kv.second, key, {"byte", "mask"});
            int byte = -1, mask = 0;
            r.range(kv.second, key, "byte", 0, 63, &byte);
            r.range(kv.second, key, "mask", 1, 255, &mask);
            c.buttons.layout[name] = {static_cast<std::size_t>(byte), static_cast<std::uint8_t>(mask)};
        }
    }
    if (btn && btn["actions"]) {
        if (!btn["actions"].IsMap())
            r.fail("buttons.actions", "must be a mapping");
        for (const auto& kv : btn["actions"]) {
            const auto name = kv.first.as<std::string>();
            const std::string key = "buttons.actions." + name;
            r.only(kv.second, key, {"press", "long", "double"});
            for (const auto& g : kv.second) {
                const auto gesture = g.first.as<std::string>();
                std::string action;
                r.one_of(kv.second, key, gesture, {known_actions().begin(), known_actions().end()}, &action);
                c.buttons.actions[name][gesture] = action;
            }
        }
    } else {
        // Two buttons are enough: "main" repeats and reports, "mode" moves between modes and maps.
        c.buttons.actions = {{"main", {{"press", "repeat"}, {"long", "status"}, {"double", "reverse"}}},
                             {"mode", {{"press", "next_mode"}, {"long", "stop"}, {"double", "next_map"}}}};
    }
    if (c.buttons.backend == "hid") {
        if (c.buttons.vendor_id == 0 || c.buttons.layout.empty())
            r.fail("buttons", "the hid backend needs vendor_id, product_id and a layout");
        for (const auto& [button, _] : c.buttons.actions) {
            if (!c.buttons.layout.count(button))
                r.fail("buttons.actions." + button, "is not in buttons.layout");
        }
    }

    const YAML::Node gd = root["guidance"];
    r.only(gd, "guidance",
           {"eye_height_m", "off_route_m", "back_on_route_m", "warn_distance_m", "method", "directions",
            "turn_ahead_m"});
    r.range(gd, "guidance", "eye_height_m", 0.5, 2.5, &c.guidance.eye_height_m);
    r.range(gd, "guidance", "off_route_m", 0.2, 3.0, &c.guidance.off_route_m);
    r.range(gd, "guidance", "back_on_route_m", 0.1, 3.0, &c.guidance.back_on_route_m);
    r.range(gd, "guidance", "warn_distance_m", 0.5, 10.0, &c.guidance.warn_distance_m);
    r.one_of(gd, "guidance", "method", {"heading", "paper"}, &c.guidance.method);
    r.one_of(gd, "guidance", "directions", {"words", "clock", "degrees"}, &c.guidance.directions);
    r.range(gd, "guidance", "turn_ahead_m", 2.0, 15.0, &c.guidance.turn_ahead_m);
    if (c.guidance.back_on_route_m >= c.guidance.off_route_m)
        r.fail("guidance.back_on_route_m", "must be below guidance.off_route_m (hysteresis)");

    const YAML::Node det = root["detector"];
    r.only(det, "detector", {"model", "dir", "manifest", "rate_hz", "threads"});
    r.get(det, "detector", "model", &c.detector.model);
    r.path(det, "detector", "dir", &c.detector.dir);
    r.path(det, "detector", "manifest", &c.detector.manifest);
    r.range(det, "detector", "rate_hz", 0.5, 30.0, &c.detector.rate_hz);
    r.range(det, "detector", "threads", 1, 8, &c.detector.threads);
    if (c.detector.model != "none" && (c.detector.dir.empty() || c.detector.manifest.empty()))
        r.fail("detector", "a model needs its dir and the manifest");

    r.path(root, "", "state_file", &c.state_file);
    r.path(root, "", "control_socket", &c.control_socket);
    r.path(root, "", "events_out", &c.events_out);
    return c;
}

DaemonConfig load_config(const std::string& path) {
    std::ifstream in(path);
    if (!in)
        throw Error(path + ": cannot read the configuration");
    std::stringstream text;
    text << in.rdbuf();
    return parse_config(text.str(), path, std::filesystem::absolute(path).parent_path().string());
}

}  // namespace blindnav::daemon
