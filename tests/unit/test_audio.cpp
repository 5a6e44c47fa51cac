// Audio through the real alsa-lib: a PCM of type `file` writes what "played" to a WAV file, which
// the test reads back to check what played, when, and on which side.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <fstream>
#include <thread>

#include "core/common/error.hpp"
#include "drivers/audio/alsa_output.hpp"
#include "drivers/audio/audio_player.hpp"
#include "drivers/audio/earcons.hpp"
#include "drivers/audio/speech.hpp"
#include "tests/support/test_support.hpp"

namespace blindnav::drivers {
namespace {

using namespace std::chrono_literals;

Clip tone(double hz, double seconds, int rate) {
    Clip c{rate, {}};
    for (int i = 0; i < static_cast<int>(seconds * rate); ++i)
        c.samples.push_back(static_cast<std::int16_t>(12000 * std::sin(2 * M_PI * hz * i / rate)));
    return c;
}

// Mean absolute level of one channel over [from, to) seconds.
double level(const test::Wav& w, int channel, double from, double to) {
    const auto a = static_cast<std::size_t>(from * w.rate), b = static_cast<std::size_t>(to * w.rate);
    double sum = 0;
    std::size_t n = 0;
    for (std::size_t i = a; i < b && 2 * i + 1 < w.samples.size(); ++i, ++n)
        sum += std::abs(w.samples[2 * i + static_cast<std::size_t>(channel)]);
    return n ? sum / static_cast<double>(n) : 0;
}

std::string file_pcm_config(const std::string& wav) {
    return "pcm.blindnav_test { type file slave.pcm \"null\" file \"" + wav + "\" format \"wav\" }";
}

TEST(Audio, PansInterruptsAndKeepsTime) {
    const std::string wav = ::testing::TempDir() + "/audio-test.wav";
    std::remove(wav.c_str());
    std::vector<PlayedSound> history;
    {
        AlsaOutput out({"blindnav_test", 22050, 0.05, file_pcm_config(wav)});
        AudioPlayer player(out);
        std::this_thread::sleep_for(200ms);
        player.play({tone(440, 0.6, 22050), 4, -1.0, "left"});  // "turn left", from the left
        std::this_thread::sleep_for(300ms);
        player.play({tone(880, 0.3, 22050), 0, +1.0, "right"});  // urgent, from the right: cuts in
        std::this_thread::sleep_for(100ms);
        player.play({tone(300, 0.3, 22050), 6, 0.0, "calm"});  // less urgent while urgent plays: dropped
        std::this_thread::sleep_for(600ms);
        EXPECT_FALSE(player.playing());
        EXPECT_EQ(player.dropped(), 1u);
        history = player.history();
    }
    const test::Wav w = test::read_wav(wav);
    ASSERT_EQ(w.channels, 2);
    ASSERT_EQ(w.rate, 22050);
    const double total = static_cast<double>(w.samples.size()) / 2 / w.rate;
    EXPECT_NEAR(total, 1.2, 0.15);  // the stream runs with the clock, silence included

    ASSERT_EQ(history.size(), 2u);
    EXPECT_EQ(history[0].label, "left");
    EXPECT_TRUE(history[0].interrupted);
    EXPECT_EQ(history[1].label, "right");
    EXPECT_FALSE(history[1].interrupted);
    const double left_start = static_cast<double>(history[0].start_frame) / w.rate;
    const double right_start = static_cast<double>(history[1].start_frame) / w.rate;
    EXPECT_NEAR(left_start, 0.2, 0.06);
    EXPECT_NEAR(right_start - left_start, 0.3, 0.06);

    EXPECT_LT(level(w, 0, 0.0, left_start - 0.02), 1);                    // silence before
    EXPECT_GT(level(w, 0, left_start + 0.02, right_start - 0.02), 3000);  // left tone on the left...
    EXPECT_LT(level(w, 1, left_start + 0.02, right_start - 0.02), 10);    // ...not on the right
    EXPECT_GT(level(w, 1, right_start + 0.02, right_start + 0.28), 3000);
    EXPECT_LT(level(w, 0, right_start + 0.02, right_start + 0.28), 10);  // the left tone was cut
    EXPECT_LT(level(w, 0, right_start + 0.35, total), 1);                // nothing after
    EXPECT_LT(level(w, 1, right_start + 0.35, total), 1);
}

TEST(Audio, EquallyUrgentWaitsForTheEnd) {
    const std::string wav = ::testing::TempDir() + "/audio-queue.wav";
    std::vector<PlayedSound> history;
    {
        AlsaOutput out({"blindnav_test", 22050, 0.05, file_pcm_config(wav)});
        AudioPlayer player(out);
        player.play({tone(440, 0.3, 22050), 4, 0, "saved"});
        std::this_thread::sleep_for(100ms);
        player.play({tone(500, 0.2, 22050), 4, 0, "stopped"});
        std::this_thread::sleep_for(600ms);
        history = player.history();
    }
    ASSERT_EQ(history.size(), 2u);
    EXPECT_FALSE(history[0].interrupted);
    EXPECT_EQ(history[1].label, "stopped");
    EXPECT_GE(history[1].start_frame, history[0].end_frame - 300);
}

TEST(Audio, BadDeviceGetsAClearError) {
    try {
        AlsaOutput out({"blindnav_no_such_pcm", 22050, 0.05, ""});
        FAIL();
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("blindnav_no_such_pcm"), std::string::npos) << e.what();
    }
    EXPECT_THROW(AlsaOutput({"x", 22050, 0.05, "pcm.x { type"}), Error);  // broken config text
}

TEST(Speech, SynthesizesOnceAndCaches) {
    Speech speech({"en", 190});
    const Clip a = speech.say("Turn left");
    EXPECT_GT(a.seconds(), 0.3);
    EXPECT_LT(a.seconds(), 2.0);  // short prompts
    double energy = 0;
    for (auto s : a.samples)
        energy += std::abs(s);
    EXPECT_GT(energy / static_cast<double>(a.samples.size()), 100);  // not silence
    const Clip b = speech.say("Turn left");
    EXPECT_EQ(a.samples, b.samples);
    EXPECT_GT(speech.say("Position lost. Stop and wait.").seconds(), a.seconds());
    EXPECT_THROW(Speech({"en", 190}), Error);  // one engine per process
}

TEST(Earcons, UrgentOnesAreDistinctAndShort) {
    for (const char* id :
         {"obstacle", "lost", "found", "off_route", "turn_left", "turn_ahead", "arrived", "mode", "error"}) {
        const Clip c = make_earcon(id, 22050);
        EXPECT_GT(c.seconds(), 0.02) << id;
        EXPECT_LT(c.seconds(), 0.6) << id;
    }
    EXPECT_NE(make_earcon("obstacle", 22050).samples, make_earcon("lost", 22050).samples);
    EXPECT_TRUE(make_earcon("unknown", 22050).samples.empty());
    const Clip joined = concatenate(make_earcon("found", 22050), 0.05, tone(440, 0.1, 22050));
    EXPECT_NEAR(joined.seconds(), make_earcon("found", 22050).seconds() + 0.15, 0.01);
}

}  // namespace
}  // namespace blindnav::drivers
