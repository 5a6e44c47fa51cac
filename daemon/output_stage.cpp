#include "daemon/output_stage.hpp"

#include <chrono>
#include <iomanip>

#include "drivers/audio/earcons.hpp"

namespace blindnav::daemon {

OutputStage::OutputStage(drivers::Speech* speech, drivers::AudioPlayer* audio, drivers::HapticPlayer* haptics,
                         std::ostream& log)
    : speech_(speech), audio_(audio), haptics_(haptics), log_(log), thread_([this] { run(); }) {}

OutputStage::~OutputStage() {
    stop_.store(true);
    thread_.join();
}

bool OutputStage::submit(Announcement a) {
    return ring_.push(std::move(a));
}

void OutputStage::run() {
    while (!stop_.load()) {
        auto a = ring_.pop();
        if (!a) {
            std::this_thread::sleep_for(std::chrono::milliseconds(2));
            continue;
        }
        // Vibration first: it needs no synthesis and reaches the user soonest.
        if (haptics_) {
            if (auto pattern = drivers::haptic_pattern(a->haptic))
                haptics_->play(*pattern, a->priority);
        }
        if (audio_) {
            drivers::Clip clip;
            try {
                const drivers::Clip earcon =
                    drivers::make_earcon(a->earcon, speech_ ? speech_->sample_rate() : 22050);
                clip = speech_ ? drivers::concatenate(earcon, 0.05, speech_->say(a->text)) : earcon;
            } catch (const std::exception& e) {
                log_ << "output: speech failed: " << e.what() << std::endl;
            }
            audio_->play({std::move(clip), a->priority, a->pan, a->kind + ": " + a->text});
        }
        if (a->captured != std::chrono::steady_clock::time_point{}) {
            capture_to_cue_.add(
                std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - a->captured)
                    .count());
        }
        spoken_.fetch_add(1);
        // Guidance cues carry their frame's time; the daemon's own words have none.
        if (a->captured != std::chrono::steady_clock::time_point{})
            log_ << "cue " << std::fixed << std::setprecision(2) << a->t << " s [" << a->kind << "] "
                 << a->text << std::endl;
        else
            log_ << "cue [" << a->kind << "] " << a->text << std::endl;
    }
}

}  // namespace blindnav::daemon
