#pragma once
// Localization-only tracking in a stored route map (verify and navigate modes): nothing is added to
// the map and nothing in it changes. Each frame gets a state with a reason a person can act on:
//   localized       the pose rests on enough map points;
//   low_confidence  few map matches, or a pose just recovered and not yet confirmed, or dead
//                   reckoning for a moment (ORB-SLAM's "VO" case, which it hides from its users);
//   lost            no pose: too dark, blurred, no texture, or a place the map does not know.

#include <optional>
#include <string>

#include <opencv2/core/mat.hpp>

#include "core/camera/camera_settings.hpp"
#include "core/data/map.hpp"
#include "core/feature/orb_extractor.hpp"
#include "core/place/keyframe_database.hpp"
#include "core/place/vocabulary.hpp"
#include "core/slam/frame.hpp"
#include "core/slam/readout_correction.hpp"
#include "core/slam/slam_context.hpp"

namespace blindnav::slam {

enum class LocalizationState { localized, low_confidence, lost };
const char* to_string(LocalizationState state);

struct LocalizationResult {
    LocalizationState state = LocalizationState::lost;
    std::string reason;                                                 // empty when localized
    Eigen::Isometry3d world_to_camera = Eigen::Isometry3d::Identity();  // valid unless lost
    int inliers = 0;
    data::KeyframeId reference = data::kNone;  // the map keyframe the pose rests on
    bool relocalized = false;                  // the pose came from place recognition this frame
    double ms = 0;                             // extraction + localization
    double extract_ms = 0;                     // of which feature extraction
    bool tried_place_recognition = false;
};

struct LocalizerOptions {
    int min_inliers_localized = 50;
    int min_inliers_tracking = 20;  // below: the pose is not trusted at all
    int relocalization_min_inliers = 40;
    std::size_t place_candidates = 8;
    int min_features = 150;              // fewer: "no texture"
    double min_mean_intensity = 12;      // darker: "too dark"
    int max_dead_reckoning_frames = 10;  // a third of a second at 30 fps, then lost
    // After this many failed place recognitions in a row, try only every `search_stride`-th frame
    // (a place query costs several tracking frames; a walker who is lost is told so meanwhile).
    int failures_before_slowing = 15;
    int search_stride = 3;
    // A frame keeping less than this share of the last frame's map matches (and fewer than
    // sudden_drop_below) is not trusted: after a fast head turn, chance matches near the old pose
    // can number dozens (see TrackerOptions); place recognition is asked instead.
    double sudden_drop_share = 0.25;
    int sudden_drop_below = 150;
    // A frame that fails while keeping less than this share of the fine detail of the walk's recent
    // localized frames (feature::fine_detail) is lost because it is "blurred", not for want of
    // texture or of a mapped place. Sharp frames seconds apart on one walk differ by up to 2x (1.6-3.3),
    // neighbouring ones by under 20 %, hence a reference that follows the walk; a 9-15 px smear or a
    // 2 px defocus takes a frame to 0.46-0.8 of its sharp value (tests/unit/test_image_sharpness.cpp).
    double blurred_share = 0.7;
    int sharpness_every = 5;  // localized frames between updates of that reference (BM_FineDetail: 0.4 ms)
};

class Localizer {
  public:
    // The map must outlive the localizer and is only read. Without a stored vocabulary one is trained
    // from the map (costs a fraction of a second per hundred keyframes).
    Localizer(const camera::CameraSettings& settings, const data::Map& map, place::Vocabulary vocabulary,
              LocalizerOptions options = {});

    LocalizationResult process(const cv::Mat& grey, Timestamp stamp);
    const place::Vocabulary& vocabulary() const { return vocabulary_; }
    // The features of the frame last given to process(), when it was localized (then it is the frame
    // the localizer keeps to track the next one from): for obstacle depth. Valid until the next call.
    const feature::Features& localized_features() const { return last_->features; }

  private:
    bool track(Frame& frame, LocalizationResult& r);
    bool relocalize(Frame& frame, LocalizationResult& r);
    LocalizationResult lose(std::string reason);

    SlamContext ctx_;
    const data::Map& map_;
    LocalizerOptions options_;
    feature::OrbExtractor extractor_;
    place::Vocabulary vocabulary_;
    place::KeyframeDatabase database_;

    std::optional<Frame> last_;                  // the last frame with a pose
    std::optional<Eigen::Isometry3d> velocity_;  // between the last poses as read (readout_)
    ReadoutCorrection readout_;                  // a rolling shutter's; nothing for a global one
    data::KeyframeId reference_ = data::kNone;
    bool unconfirmed_ = false;  // relocalized on the previous frame
    int dead_reckoning_ = 0;
    int failed_searches_ = 0;
    int last_inliers_ = 0;        // of the last frame with a pose from tracking or recognition
    double sharp_reference_ = 0;  // recent localized frames' fine detail (0: not measured yet)
    int since_sharpness_ = 0;     // localized frames since it was last updated
    std::uint64_t index_ = 0;
};

}  // namespace blindnav::slam
