// Button gestures, HID report decoding and the control socket.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "core/common/error.hpp"
#include "drivers/buttons/control_socket.hpp"
#include "drivers/buttons/gestures.hpp"
#include "drivers/buttons/hid_buttons.hpp"

namespace blindnav::drivers {
namespace {

std::vector<ButtonGesture> run(GestureDetector& d, const std::vector<std::tuple<double, bool>>& edges,
                               double until) {
    std::vector<ButtonGesture> out;
    std::size_t next = 0;
    for (double t = 0; t <= until; t += 0.01) {
        while (next < edges.size() && std::get<0>(edges[next]) <= t + 1e-9) {
            d.edge("main", std::get<1>(edges[next]), std::get<0>(edges[next]));
            ++next;
        }
        for (auto& g : d.poll(t))
            out.push_back(g);
    }
    return out;
}

TEST(Gestures, PressLongAndDouble) {
    GestureDetector d({0.8, 0.35});
    auto g = run(d, {{0.10, true}, {0.20, false}}, 1.0);
    ASSERT_EQ(g.size(), 1u);
    EXPECT_EQ(g[0].gesture, Gesture::press);
    EXPECT_GT(g[0].t, 0.20 + 0.35);  // only once no second press can come

    GestureDetector d2({0.8, 0.35});
    g = run(d2, {{0.10, true}, {1.50, false}}, 2.0);
    ASSERT_EQ(g.size(), 1u);
    EXPECT_EQ(g[0].gesture, Gesture::long_press);
    EXPECT_LT(g[0].t, 1.0);  // reported while still held

    GestureDetector d3({0.8, 0.35});
    g = run(d3, {{0.10, true}, {0.18, false}, {0.30, true}, {0.38, false}}, 1.5);
    ASSERT_EQ(g.size(), 1u);
    EXPECT_EQ(g[0].gesture, Gesture::double_press);

    // Two presses too far apart are two presses.
    GestureDetector d4({0.8, 0.35});
    g = run(d4, {{0.10, true}, {0.18, false}, {0.80, true}, {0.88, false}}, 2.0);
    ASSERT_EQ(g.size(), 2u);
    EXPECT_EQ(g[0].gesture, Gesture::press);
    EXPECT_EQ(g[1].gesture, Gesture::press);

    // A repeated "down" report (HID repeats reports) is not a new press.
    GestureDetector d5({0.8, 0.35});
    g = run(d5, {{0.10, true}, {0.12, true}, {0.2, false}}, 1.0);
    ASSERT_EQ(g.size(), 1u);
    EXPECT_EQ(g[0].gesture, Gesture::press);
}

TEST(HidReport, EdgesOfConfiguredBits) {
    const std::vector<HidButton> layout{{"main", 1, 0x01}, {"mode", 1, 0x04}, {"far", 9, 0x01}};
    const std::uint8_t before[4] = {0x01, 0x00, 0, 0};
    const std::uint8_t after[4] = {0x01, 0x05, 0, 0};
    auto e = decode_report(layout, before, after, 4);
    ASSERT_EQ(e.size(), 2u);  // "far" lies beyond a short report: no edge from nothing
    EXPECT_EQ(e[0].button, "main");
    EXPECT_TRUE(e[0].down);
    EXPECT_EQ(e[1].button, "mode");
    const std::uint8_t released[4] = {0x01, 0x04, 0, 0};
    e = decode_report(layout, after, released, 4);
    ASSERT_EQ(e.size(), 1u);
    EXPECT_EQ(e[0].button, "main");
    EXPECT_FALSE(e[0].down);
}

TEST(HidButtons, ReportsBecomeEdgesAndAnUnplugReleasesEverything) {
    InProcessHid* current = nullptr;
    int opens = 0;
    std::vector<std::string> changes;
    HidSettings settings{0x1209, 0x0001, {{"main", 1, 0x01}, {"mode", 1, 0x02}}, 0.01};
    HidButtons buttons(
        settings, [&](bool connected, const std::string&) { changes.push_back(connected ? "on" : "off"); },
        [&]() -> std::unique_ptr<HidDevice> {
            if (++opens == 2)
                return nullptr;  // absent once while reconnecting
            auto d = std::make_unique<InProcessHid>();
            current = d.get();
            return d;
        });
    ASSERT_NE(current, nullptr);
    current->feed({0x00, 0x01});
    auto e = buttons.poll(10);
    ASSERT_EQ(e.size(), 1u);
    EXPECT_EQ(e[0].button, "main");
    EXPECT_TRUE(e[0].down);
    current->feed({0x00, 0x03});
    e = buttons.poll(10);
    ASSERT_EQ(e.size(), 1u);
    EXPECT_EQ(e[0].button, "mode");
    EXPECT_TRUE(buttons.poll(5).empty());  // timeout: nothing
    current->unplug();
    e = buttons.poll(10);
    ASSERT_EQ(e.size(), 2u);  // both held buttons are released, none stays "held"
    EXPECT_FALSE(e[0].down);
    EXPECT_FALSE(e[1].down);
    current = nullptr;
    for (int i = 0; i < 100 && !current; ++i)
        buttons.poll(5);
    ASSERT_NE(current, nullptr);  // came back
    current->feed({0x00, 0x02});
    e = buttons.poll(10);
    ASSERT_EQ(e.size(), 1u);
    EXPECT_EQ(e[0].button, "mode");
    EXPECT_TRUE(e[0].down);
    EXPECT_EQ(changes, (std::vector<std::string>{"on", "off", "on"}));
}

TEST(ControlSocket, AnswersLineByLine) {
    const std::string path = ::testing::TempDir() + "/ctl-test.sock";
    std::vector<std::string> seen;
    {
        ControlSocket s(path, [&](const std::string& line) {
            seen.push_back(line);
            if (line == "boom")
                throw Error("it broke");
            return "echo " + line;
        });
        EXPECT_EQ(send_control_command(path, "status"), "echo status");
        EXPECT_EQ(send_control_command(path, "action repeat"), "echo action repeat");
        EXPECT_EQ(send_control_command(path, "boom"), "error it broke");  // a failing handler answers
        EXPECT_EQ(send_control_command(path, std::string(5000, 'x')), "error line too long");
    }
    EXPECT_EQ(seen.size(), 3u);
    EXPECT_FALSE(std::filesystem::exists(path));  // removed on stop
    EXPECT_THROW(send_control_command(path, "status"), Error);
}

TEST(ControlSocket, ReplacesAStaleSocketButNotAFile) {
    const std::string path = ::testing::TempDir() + "/ctl-stale.sock";
    {
        ControlSocket first(path, [](const std::string&) { return std::string("one"); });
    }
    {
        ControlSocket again(path, [](const std::string&) { return std::string("two"); });
        EXPECT_EQ(send_control_command(path, "x"), "two");
    }
    const std::string file = ::testing::TempDir() + "/ctl-file";
    std::ofstream(file) << "precious";
    EXPECT_THROW(ControlSocket(file, [](const std::string&) { return std::string(); }), Error);
    std::ifstream in(file);
    std::string content;
    in >> content;
    EXPECT_EQ(content, "precious");
}

}  // namespace
}  // namespace blindnav::drivers
