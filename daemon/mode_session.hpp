#pragma once
// What each mode does with a frame. The pipeline thread owns one session at a time and feeds it
// every frame it takes; a session says what to announce. Ending a session (mode change, stop,
// shutdown) is where a recording is saved and a verification gives its verdict.

#include <memory>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>
#include <opencv2/core/mat.hpp>

#include "core/camera/camera_settings.hpp"
#include "core/session/navigation_session.hpp"
#include "core/session/route_session.hpp"
#include "core/session/verification.hpp"
#include "core/slam/recorder.hpp"
#include "daemon/announcement.hpp"
#include "daemon/config.hpp"
#include "daemon/map_store.hpp"

namespace blindnav::daemon {

struct DetectionBatch {
    double t = 0;  // of the frame they were found in
    std::vector<session::DetectedObject> objects;
};

class ModeSession {
  public:
    virtual ~ModeSession() = default;
    virtual const char* mode() const = 0;
    // One frame; what to announce now, if anything. `events` gets JSON lines when non-null.
    virtual std::optional<Announcement> process(const cv::Mat& grey, double t,
                                                const DetectionBatch* detections, std::ostream* events) = 0;
    // The mode ends: what to announce about it (saved map, verdict).
    virtual std::optional<Announcement> finish() = 0;
    virtual std::optional<Announcement> repeat_last() const { return std::nullopt; }
    // A short spoken status ("navigating route 1, 12 metres to go").
    virtual std::string status() const = 0;
    virtual nlohmann::json status_json() const = 0;
    virtual bool wants_detections() const { return false; }
    // Said after the mode's name when it starts ("Navigating route 3."): what the user must know
    // before setting off, such as where the route has a gap. Empty: nothing.
    virtual std::string start_note() const { return ""; }
    std::size_t frames() const { return frames_; }

  protected:
    std::size_t frames_ = 0;
};

// Record: builds a map of the helper's walk; saved into the store when the mode ends. With
// `paced_by_mapping` (a replay with no clock of its own), tracking waits for mapping
// (slam::RecorderOptions::paced_by_mapping) so that the map does not depend on the machine's load.
std::unique_ptr<ModeSession> make_record_session(const camera::CameraSettings& camera, MapStore& store,
                                                 std::string name, const GuidanceConfig& guidance,
                                                 bool paced_by_mapping);
// Verify and navigate: localize in a stored map (throws blindnav::Error for a bad map).
// Verify also judges the map's floor and scale with the configured eye height.
std::unique_ptr<ModeSession> make_verify_session(const camera::CameraSettings& camera, const MapStore& store,
                                                 const std::string& name, const GuidanceConfig& guidance);
std::unique_ptr<ModeSession> make_navigate_session(const camera::CameraSettings& camera,
                                                   const MapStore& store, const std::string& name,
                                                   const GuidanceConfig& guidance, bool reverse,
                                                   bool with_detector);

// Map names are spoken: "route-3" is said "route 3".
std::string spoken_name(const std::string& map_name);

// What the helper hears when a recording is saved: the route's length, and a warning to verify the
// map first when its floor was not found (`length_m` empty: no metric scale) or its scale drifts
// along the route by more than verify accepts (session::kMaxScaleSpread). `gaps`: where the route
// has a stretch no map segment covers (session::gap_sentences), said after it; with no metric
// length, how many there are.
std::string saved_sentence(const std::string& map_name, std::optional<double> length_m, double scale_spread,
                           const std::vector<std::string>& gaps = {}, std::size_t gap_count = 0);

}  // namespace blindnav::daemon
