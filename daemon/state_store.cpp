#include "daemon/state_store.hpp"

#include <filesystem>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "core/common/error.hpp"
#include "core/mapfile/map_file.hpp"

namespace blindnav::daemon {

PersistentState load_state(const std::string& path, std::string* warning) {
    PersistentState s;
    std::ifstream in(path);
    if (!in)
        return s;  // first start
    std::stringstream text;
    text << in.rdbuf();
    try {
        const auto j = nlohmann::json::parse(text.str());
        s.map = j.value("map", "");
        s.mode = j.value("mode", "idle");
        s.reverse = j.value("reverse", false);
        if (s.mode != "idle" && s.mode != "verify" && s.mode != "navigate")
            s.mode = "idle";
    } catch (const std::exception& e) {
        if (warning)
            *warning = path + ": unreadable state, starting from defaults (" + e.what() + ")";
        return PersistentState{};
    }
    return s;
}

void save_state(const std::string& path, const PersistentState& state) {
    const nlohmann::json j{{"map", state.map}, {"mode", state.mode}, {"reverse", state.reverse}};
    const std::string text = j.dump() + "\n";
    if (const auto dir = std::filesystem::path(path).parent_path(); !dir.empty())
        std::filesystem::create_directories(dir);
    mapfile::write_atomically(path, std::vector<std::uint8_t>(text.begin(), text.end()));
}

}  // namespace blindnav::daemon
