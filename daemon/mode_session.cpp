#include "daemon/mode_session.hpp"

#include <algorithm>
#include <cmath>

#include "core/common/error.hpp"
#include "core/session/events.hpp"
#include "core/session/recording.hpp"
#include "core/slam/localizer.hpp"

namespace blindnav::daemon {

std::string spoken_name(const std::string& map_name) {
    std::string s = map_name;
    for (char& c : s) {
        if (c == '-' || c == '_')
            c = ' ';
    }
    return s;
}

namespace {

std::string metres_text(double m) {
    const long r = std::lround(m);
    return std::to_string(r) + (r == 1 ? " metre" : " metres");
}

}  // namespace

std::string saved_sentence(const std::string& map_name, std::optional<double> length_m, double scale_spread,
                           const std::vector<std::string>& gaps, std::size_t gap_count) {
    std::string s = spoken_name(map_name) + " saved";
    // Stretches that tracking lost and never joined again are not mapped: the helper walks them again.
    std::string gap;
    for (const std::string& g : gaps)
        gap += " " + g;
    if (gap.empty() && gap_count > 0)
        gap = " The route has " + std::to_string(gap_count) + (gap_count == 1 ? " gap" : " gaps") +
              ": record it again.";
    if (!length_m)
        return s + ", but its floor was not found: verify it before use." + gap;
    s += ", " + metres_text(*length_m);
    if (scale_spread > session::kMaxScaleSpread)
        s += ", but its scale drifts: verify it before use";
    return s + "." + gap;
}

namespace {

class RecordSession final : public ModeSession {
  public:
    RecordSession(const camera::CameraSettings& camera, MapStore& store, std::string name,
                  const GuidanceConfig& guidance, bool paced_by_mapping)
        : camera_(camera),
          store_(store),
          name_(std::move(name)),
          guidance_(guidance),
          recorder_(camera, {.sequential = false, .paced_by_mapping = paced_by_mapping}) {}

    const char* mode() const override { return "record"; }

    std::optional<Announcement> process(const cv::Mat& grey, double t, const DetectionBatch*,
                                        std::ostream* events) override {
        const slam::FrameRecord& r = recorder_.process(grey, Timestamp::from_seconds(t));
        ++frames_;
        state_ = r.state;
        if (events) {
            nlohmann::ordered_json j{{"type", "record"}, {"t", t}, {"state", slam::to_string(r.state)}};
            *events << j.dump() << "\n";
        }
        // The helper hears when tracking fails and when it is back: the map has a hole otherwise.
        std::optional<Announcement> a;
        if (r.state == slam::TrackingState::lost && last_state_ == slam::TrackingState::ok)
            a = say("record", "Tracking lost. Go back a few steps slowly.", kUrgentPriority, "lost", "long");
        else if (r.state == slam::TrackingState::ok && last_state_ != slam::TrackingState::ok)
            a = say("record", ever_ok_ ? "Tracking again." : "Map started. Walk the route.", kInfoPriority,
                    "found");
        if (!a && recorder_.loops() > loops_said_) {
            loops_said_ = recorder_.loops();
            a = say("record", "Loop closed.", kInfoPriority, "found", "short");
        }
        ever_ok_ = ever_ok_ || r.state == slam::TrackingState::ok;
        last_state_ = r.state;
        if (a)
            a->t = t;
        return a;
    }

    std::optional<Announcement> finish() override {
        recorder_.finish();
        if (recorder_.map().keyframe_count() < 2)
            return say("map", "Nothing recorded: the map never started.", kUrgentPriority, "error", "long");
        try {
            const session::SavedMap saved =
                session::save_recording(recorder_, camera_, store_.path_of(name_));
            std::optional<double> length;
            double spread = 0;
            std::vector<std::string> gaps;
            try {
                const session::RoutePlan plan =
                    session::route_plan(recorder_.map(), guidance_.eye_height_m, false, name_);
                length = plan.mapped_length_m();
                for (const session::RouteLeg& leg : plan.legs)
                    spread = std::max(spread, leg.geometry.floor.height_spread);
                gaps = session::gap_sentences(plan);
            } catch (const Error&) {
                // No floor, no metric length: the sentence says so.
            }
            saved_bytes_ = saved.bytes;
            return say("map",
                       saved_sentence(name_, length, spread, gaps, session::route_gaps(recorder_.map())),
                       kInfoPriority, "arrived", "triple");
        } catch (const Error& e) {
            save_error_ = e.what();
            return say("error", "The map could not be saved.", kUrgentPriority, "error", "long");
        }
    }

    std::string status() const override {
        return "Recording " + spoken_name(name_) +
               (state_ == slam::TrackingState::ok ? ", tracking." : ", not tracking.");
    }
    nlohmann::json status_json() const override {
        std::size_t keyframes = 0;
        {
            auto lock = recorder_.map().lock();  // the mapping thread culls keyframes meanwhile
            keyframes = recorder_.map().keyframe_count();
        }
        return {{"mode", "record"},
                {"map", name_},
                {"frames", frames_},
                {"state", slam::to_string(state_)},
                {"keyframes", keyframes},
                {"loops", recorder_.loops()},
                {"saved_bytes", saved_bytes_},
                {"save_error", save_error_}};
    }

  private:
    camera::CameraSettings camera_;
    MapStore& store_;
    std::string name_;
    GuidanceConfig guidance_;
    slam::Recorder recorder_;
    slam::TrackingState state_ = slam::TrackingState::initializing,
                        last_state_ = slam::TrackingState::initializing;
    bool ever_ok_ = false;
    int loops_said_ = 0;
    std::uintmax_t saved_bytes_ = 0;
    std::string save_error_;
};

class VerifySession final : public ModeSession {
  public:
    VerifySession(std::unique_ptr<session::LoadedMap> map, std::string name, double eye_height_m)
        : map_(std::move(map)),
          name_(std::move(name)),
          localizer_(map_->settings, *map_->file.map, map_->vocabulary),
          tally_(*map_->file.map) {
        for (std::string& problem : session::geometry_problems(*map_->file.map, eye_height_m, map_->scale))
            tally_.add_map_problem(std::move(problem));
    }

    const char* mode() const override { return "verify"; }

    std::optional<Announcement> process(const cv::Mat& grey, double t, const DetectionBatch*,
                                        std::ostream* events) override {
        const slam::LocalizationResult r = localizer_.process(grey, Timestamp::from_seconds(t));
        tally_.add(r, t);
        ++frames_;
        if (events) {
            nlohmann::ordered_json j{{"type", "verify"}, {"t", t}, {"state", slam::to_string(r.state)}};
            *events << j.dump() << "\n";
        }
        std::optional<Announcement> a;
        if (r.state == slam::LocalizationState::localized && !localized_)
            a = say("relocalized", "Position found", kInfoPriority, "found", "short");
        else if (r.state == slam::LocalizationState::lost && localized_)
            a = say("lost", "Position lost", kUrgentPriority, "lost", "long");
        if (r.state == slam::LocalizationState::localized)
            localized_ = true;
        else if (r.state == slam::LocalizationState::lost)
            localized_ = false;
        if (a)
            a->t = t;
        return a;
    }

    std::optional<Announcement> finish() override {
        const session::Verdict v = tally_.verdict();
        verdict_ = v.summary;
        return say(
            "verdict",
            (v.usable ? "Map " + spoken_name(name_) + " is usable."
                      : "Map " + spoken_name(name_) + " is not good enough: " + v.problems.front() + "."),
            kInfoPriority, v.usable ? "arrived" : "error", v.usable ? "triple" : "long");
    }

    std::string status() const override {
        return "Verifying " + spoken_name(name_) + ", " +
               std::to_string(static_cast<int>(100 * tally_.route_coverage())) +
               " percent of the route seen.";
    }
    nlohmann::json status_json() const override {
        const session::Verdict v = tally_.verdict();
        return {{"mode", "verify"},
                {"map", name_},
                {"frames", frames_},
                {"localized", tally_.localized()},
                {"route_coverage", tally_.route_coverage()},
                {"usable", v.usable},
                {"verdict", v.summary}};
    }

  private:
    std::unique_ptr<session::LoadedMap> map_;
    std::string name_;
    slam::Localizer localizer_;
    session::VerificationTally tally_;
    bool localized_ = false;
    std::string verdict_;
};

class NavigateSession final : public ModeSession {
  public:
    NavigateSession(std::unique_ptr<session::LoadedMap> map, std::string name, const GuidanceConfig& guidance,
                    bool reverse, bool with_detector)
        : map_(std::move(map)),
          name_(std::move(name)),
          with_detector_(with_detector),
          navigation_(
              *map_, session::route_plan(*map_->file.map, guidance.eye_height_m, reverse, name_, map_->scale),
              options(guidance, with_detector)) {}

    const char* mode() const override { return "navigate"; }
    bool wants_detections() const override { return with_detector_; }
    std::string start_note() const override {
        std::string note;
        for (const std::string& gap : session::gap_sentences(navigation_.plan(), "guidance pauses there"))
            note += (note.empty() ? "" : " ") + gap;
        return note;
    }

    std::optional<Announcement> process(const cv::Mat& grey, double t, const DetectionBatch* detections,
                                        std::ostream* events) override {
        const session::NavigationStep s = navigation_.step(
            grey, t, detections ? &detections->objects : nullptr, detections ? detections->t : 0);
        ++frames_;
        last_ = s.guidance;
        state_ = s.localization.state;
        if (events) {
            *events << session::frame_event(s, navigation_.ground().metres_per_unit()).dump() << "\n";
            if (s.cue)
                *events << session::cue_event(*s.cue).dump() << "\n";
        }
        if (!s.cue)
            return std::nullopt;
        return from_cue(*s.cue);
    }

    std::optional<Announcement> finish() override { return std::nullopt; }
    std::optional<Announcement> repeat_last() const override {
        if (auto c = navigation_.repeat_last())
            return from_cue(*c);
        return std::nullopt;
    }

    std::string status() const override {
        if (state_ != slam::LocalizationState::localized || !last_.valid)
            return "Navigating " + spoken_name(name_) + ", position not known.";
        return "Navigating " + spoken_name(name_) + ", " + metres_text(last_.route_left) + " to go.";
    }
    nlohmann::json status_json() const override {
        return {{"mode", "navigate"},
                {"map", name_},
                {"frames", frames_},
                {"state", slam::to_string(state_)},
                {"route_left", last_.route_left},
                {"arrived", last_.arrived}};
    }

  private:
    static session::NavigationOptions options(const GuidanceConfig& g, bool with_detector) {
        session::NavigationOptions o;
        o.with_detections = with_detector;
        o.guide.off_route_m = g.off_route_m;
        o.guide.back_on_route_m = g.back_on_route_m;
        o.guide.method = g.method == "paper" ? guidance::StepMethod::paper : guidance::StepMethod::heading;
        o.warn_distance_m = g.warn_distance_m;
        o.cues.directions = *guidance::direction_words_from(g.directions);  // validated by the config
        o.cues.turn_ahead_m = g.turn_ahead_m;
        return o;
    }

    std::unique_ptr<session::LoadedMap> map_;
    std::string name_;
    bool with_detector_;
    session::NavigationSession navigation_;
    guidance::Guidance last_;
    slam::LocalizationState state_ = slam::LocalizationState::lost;
};

}  // namespace

std::unique_ptr<ModeSession> make_record_session(const camera::CameraSettings& camera, MapStore& store,
                                                 std::string name, const GuidanceConfig& guidance,
                                                 bool paced_by_mapping) {
    return std::make_unique<RecordSession>(camera, store, std::move(name), guidance, paced_by_mapping);
}

std::unique_ptr<ModeSession> make_verify_session(const camera::CameraSettings& camera, const MapStore& store,
                                                 const std::string& name, const GuidanceConfig& guidance) {
    return std::make_unique<VerifySession>(session::load_map(store.path_of(name), camera), name,
                                           guidance.eye_height_m);
}

std::unique_ptr<ModeSession> make_navigate_session(const camera::CameraSettings& camera,
                                                   const MapStore& store, const std::string& name,
                                                   const GuidanceConfig& guidance, bool reverse,
                                                   bool with_detector) {
    return std::make_unique<NavigateSession>(session::load_map(store.path_of(name), camera), name, guidance,
                                             reverse, with_detector);
}

}  // namespace blindnav::daemon
