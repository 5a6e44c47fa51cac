// The daemon's configuration, map store and saved state: what a technician or a bad USB stick can
// throw at them.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "core/common/error.hpp"
#include "core/mapfile/map_file.hpp"
#include "daemon/config.hpp"
#include "daemon/map_store.hpp"
#include "daemon/mode_session.hpp"
#include "daemon/state_store.hpp"
#include "tests/support/map_fixture.hpp"

namespace blindnav::daemon {
namespace {

namespace fs = std::filesystem;

std::string temp_dir(const std::string& name) {
    const fs::path p = fs::path(::testing::TempDir()) / name;
    fs::remove_all(p);
    fs::create_directories(p);
    return p.string();
}

std::string expect_config_error(const std::string& yaml, const std::string& base) {
    try {
        parse_config(yaml, "test.yaml", base);
    } catch (const Error& e) {
        return e.what();
    }
    ADD_FAILURE() << "accepted:\n" << yaml;
    return {};
}

// What the helper hears when a recording is saved: the length, and a warning whenever the map
// must be verified before a blind user relies on it.
TEST(SavedSentence, SaysTheLengthAndWarnsWhenTheMapNeedsVerifying) {
    const std::string good = saved_sentence("route-3", 24.4, 0.02);
    EXPECT_EQ(good.rfind("route 3 saved", 0), 0u) << good;
    EXPECT_NE(good.find("24 metres"), std::string::npos) << good;
    EXPECT_EQ(good.find("verify"), std::string::npos) << good;
    EXPECT_NE(saved_sentence("r", 1.2, 0).find(", 1 metre."), std::string::npos);

    // At the limit verify still accepts, no warning; beyond it, one.
    EXPECT_EQ(saved_sentence("route-3", 24.4, session::kMaxScaleSpread).find("verify"), std::string::npos);
    const std::string drifting = saved_sentence("route-3", 24.4, session::kMaxScaleSpread + 0.01);
    EXPECT_NE(drifting.find("scale drifts"), std::string::npos) << drifting;
    EXPECT_NE(drifting.find("verify it before use"), std::string::npos) << drifting;

    // Without a floor there is no metric scale: no length is said, and the map must be verified.
    const std::string no_floor = saved_sentence("route-3", std::nullopt, 0);
    EXPECT_NE(no_floor.find("floor was not found"), std::string::npos) << no_floor;
    EXPECT_NE(no_floor.find("verify it before use"), std::string::npos) << no_floor;
    EXPECT_EQ(no_floor.find("metre"), std::string::npos) << no_floor;

    // Part of the walk mapped in a segment never joined to the route: the helper hears where the
    // gap is, after the length; without a metric length, how many gaps there are.
    const std::string gap = saved_sentence("route-3", 24.4, 0.02,
                                           {"The route has a gap after 7 metres: walk that part again."}, 1);
    EXPECT_EQ(gap, good + " The route has a gap after 7 metres: walk that part again.") << gap;
    const std::string unscaled = saved_sentence("route-3", std::nullopt, 0, {}, 2);
    EXPECT_NE(unscaled.find("floor was not found"), std::string::npos) << unscaled;
    EXPECT_NE(unscaled.find("The route has 2 gaps: record it again."), std::string::npos) << unscaled;
    EXPECT_EQ(saved_sentence("route-3", 24.4, 0.02, {}, 0), good);
}

TEST(DaemonConfig, MinimalFileGetsDefaultsAndResolvedPaths) {
    const std::string dir = temp_dir("config-min");
    std::ofstream(dir + "/cam.yaml") << "%YAML:1.0\n";
    const DaemonConfig c =
        parse_config("camera:\n  calibration: cam.yaml\nmaps:\n  store: maps\n", "t.yaml", dir);
    EXPECT_EQ(c.camera.source, "v4l2");
    EXPECT_EQ(c.camera.calibration, (fs::path(dir) / "cam.yaml").string());
    EXPECT_EQ(c.maps.store, (fs::path(dir) / "maps").string());
    EXPECT_DOUBLE_EQ(c.guidance.off_route_m, 0.60);
    EXPECT_EQ(c.buttons.actions.at("mode").at("press"), "next_mode");
    EXPECT_EQ(c.buttons.actions.at("main").at("press"), "repeat");
}

TEST(DaemonConfig, BadValuesNameTheKey) {
    const std::string dir = temp_dir("config-bad");
    std::ofstream(dir + "/cam.yaml") << "%YAML:1.0\n";
    const std::string cam = "camera:\n  calibration: cam.yaml\n";
    EXPECT_NE(expect_config_error("camera:\n  source: v4l2\n", dir).find("camera.calibration"),
              std::string::npos);
    EXPECT_NE(expect_config_error("camera:\n  calibration: nothere.yaml\n", dir).find("no such file"),
              std::string::npos);
    EXPECT_NE(
        expect_config_error(cam + "guidance:\n  eye_height_m: 3.5\n", dir).find("guidance.eye_height_m"),
        std::string::npos);
    EXPECT_NE(expect_config_error(cam + "guidance:\n  eye_heigth_m: 1.5\n", dir).find("unknown key"),
              std::string::npos);
    EXPECT_NE(expect_config_error(cam + "camera2: {}\n", dir).find("camera2"), std::string::npos);
    EXPECT_NE(expect_config_error(cam + "guidance:\n  off_route_m: 0.4\n  back_on_route_m: 0.5\n", dir)
                  .find("hysteresis"),
              std::string::npos);
    EXPECT_NE(expect_config_error(cam + "guidance:\n  method: magic\n", dir).find("heading"),
              std::string::npos);
    EXPECT_NE(expect_config_error(cam + "guidance:\n  eye_height_m: tall\n", dir).find("wrong type"),
              std::string::npos);
    EXPECT_NE(expect_config_error(cam + "haptics:\n  backend: gpio\n  lines: [17]\n", dir).find("two GPIO"),
              std::string::npos);
    EXPECT_NE(
        expect_config_error(cam + "buttons:\n  backend: hid\n  vendor_id: 0x1234\n", dir).find("layout"),
        std::string::npos);
    EXPECT_NE(
        expect_config_error(cam + "buttons:\n  actions:\n    main: {press: explode}\n", dir).find("explode"),
        std::string::npos);
    EXPECT_NE(expect_config_error(cam + "maps:\n  usb_folder: ../etc\n", dir).find("plain folder"),
              std::string::npos);
    EXPECT_NE(expect_config_error("camera: [1, 2\n", dir).find("not valid YAML"), std::string::npos);
    EXPECT_NE(expect_config_error("", dir).find("empty"), std::string::npos);
}

TEST(DaemonConfig, TheShippedExampleIsValid) {
    const fs::path example = fs::path(BLINDNAV_SOURCE_DIR) / "config" / "blindnavd.yaml";
    ASSERT_TRUE(fs::exists(example));
    std::ifstream in(example);
    std::stringstream text;
    text << in.rdbuf();
    // Its calibration path points into /etc; check everything else against a present file.
    const std::string dir = temp_dir("config-example");
    std::ofstream(dir + "/camera.yaml") << "%YAML:1.0\n";
    std::string yaml = text.str();
    const auto at = yaml.find("/etc/blindnav/camera.yaml");
    ASSERT_NE(at, std::string::npos);
    yaml.replace(at, std::string("/etc/blindnav/camera.yaml").size(), dir + "/camera.yaml");
    EXPECT_NO_THROW(parse_config(yaml, example.string(), dir));
}

TEST(MapStore, NamesCannotEscapeTheFolder) {
    for (const char* bad : {"", "../x", "a/b", "-rf", "UPPER", "x.map", "a b", "\xc3\xa9t\xc3\xa9",
                            "aaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaa"}) {
        EXPECT_FALSE(valid_map_name(bad)) << bad;
    }
    for (const char* good : {"route-1", "home_to_shop", "a"})
        EXPECT_TRUE(valid_map_name(good)) << good;
    MapStore store(temp_dir("store-names"), 1 << 20);
    EXPECT_THROW(store.path_of("../../etc/passwd"), Error);
    EXPECT_EQ(store.next_free_name(), "route-1");
}

std::vector<std::uint8_t> fixture_map_bytes() {
    data::Map map;
    test::build_fixture_map(map);
    return mapfile::encode(test::fixture_settings(), map);
}

TEST(MapStore, ImportsValidMapsAndRefusesTheRest) {
    const std::string usb = temp_dir("usb-maps");
    const auto good = fixture_map_bytes();
    mapfile::write_atomically(usb + "/Home To Shop.map", good);
    auto corrupt = good;
    corrupt[corrupt.size() / 2] ^= 0x40;
    mapfile::write_atomically(usb + "/corrupt.map", corrupt);
    mapfile::write_atomically(usb + "/huge.map", std::vector<std::uint8_t>(3 << 20, 0));
    std::ofstream(usb + "/notes.txt") << "not a map";
    fs::create_symlink("/etc/passwd", usb + "/link.map");
    fs::create_directories(usb + "/folder.map");
    mapfile::write_atomically(usb + "/bad$name.map", good);

    const std::string store_dir = temp_dir("store-import");
    MapStore store(store_dir, 2 << 20);
    const ImportResult r = store.import_from(usb);
    ASSERT_EQ(r.imported.size(), 1u);
    EXPECT_EQ(r.imported[0], "home-to-shop");
    EXPECT_EQ(store.list(), std::vector<std::string>{"home-to-shop"});
    std::set<std::string> refused;
    for (const auto& [file, why] : r.refused)
        refused.insert(file);
    EXPECT_EQ(refused, (std::set<std::string>{"corrupt.map", "huge.map", "bad$name.map"}));
    // The stored copy is byte-identical to what was validated.
    EXPECT_EQ(read_file_nofollow(store.path_of("home-to-shop"), 2 << 20), good);
    // Nothing else was written into the store (no temp files left behind).
    std::size_t files = 0;
    for ([[maybe_unused]] const auto& e : fs::directory_iterator(store_dir))
        ++files;
    EXPECT_EQ(files, 1u);
    EXPECT_TRUE(store.import_from(usb + "/missing").imported.empty());
}

TEST(MapStore, ExportCopiesMissingMapsOnly) {
    MapStore store(temp_dir("store-export"), 2 << 20);
    mapfile::write_atomically(store.path_of("route-1"), fixture_map_bytes());
    mapfile::write_atomically(store.path_of("route-2"), fixture_map_bytes());
    const std::string out = temp_dir("usb-export") + "/from-device";
    EXPECT_EQ(store.export_to(out), (std::vector<std::string>{"route-1", "route-2"}));
    EXPECT_TRUE(store.export_to(out).empty());  // never overwrites the stick's files
    EXPECT_EQ(read_file_nofollow(out + "/route-1.map", 2 << 20), fixture_map_bytes());
    EXPECT_EQ(store.next_free_name(), "route-3");
}

TEST(StateStore, RoundTripAndCorruptFile) {
    const std::string path = temp_dir("state") + "/state.json";
    EXPECT_EQ(load_state(path).mode, "idle");  // first start
    save_state(path, {"route-2", "navigate", true});
    const PersistentState s = load_state(path);
    EXPECT_EQ(s.map, "route-2");
    EXPECT_EQ(s.mode, "navigate");
    EXPECT_TRUE(s.reverse);
    std::ofstream(path) << "{\"map\": \"route-2\", \"mo";
    std::string warning;
    const PersistentState d = load_state(path, &warning);
    EXPECT_EQ(d.mode, "idle");
    EXPECT_EQ(d.map, "");
    EXPECT_NE(warning.find("unreadable"), std::string::npos);
    save_state(path, {"x", "record", false});
    EXPECT_EQ(load_state(path).mode, "idle");  // a recording is never resumed
}

}  // namespace
}  // namespace blindnav::daemon
