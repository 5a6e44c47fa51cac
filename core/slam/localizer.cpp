#include "core/slam/localizer.hpp"

#include <chrono>
#include <optional>

#include <opencv2/core.hpp>

#include "core/feature/image_sharpness.hpp"
#include "core/place/map_places.hpp"
#include "core/slam/map_tracking.hpp"

namespace blindnav::slam {

const char* to_string(LocalizationState s) {
    switch (s) {
        case LocalizationState::localized:
            return "localized";
        case LocalizationState::low_confidence:
            return "low_confidence";
        case LocalizationState::lost:
            return "lost";
    }
    return "?";
}

Localizer::Localizer(const camera::CameraSettings& settings, const data::Map& map,
                     place::Vocabulary vocabulary, LocalizerOptions options)
    : map_(map),
      options_(options),
      extractor_(settings.orb, settings.camera),
      vocabulary_(std::move(vocabulary)) {
    ctx_ = make_slam_context(settings, extractor_);
    if (vocabulary_.empty())
        vocabulary_ = place::train_vocabulary(map_);
    database_ = place::index_keyframes(map_, vocabulary_);
}

LocalizationResult Localizer::lose(std::string reason) {
    last_.reset();
    velocity_.reset();
    unconfirmed_ = false;
    dead_reckoning_ = 0;
    LocalizationResult r;
    r.state = LocalizationState::lost;
    r.reason = std::move(reason);
    return r;
}

LocalizationResult Localizer::process(const cv::Mat& grey, Timestamp stamp) {
    const auto start = std::chrono::steady_clock::now();
    double extract_ms = 0;
    bool tried = false;
    auto finish = [&](LocalizationResult r) {
        r.ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
        r.extract_ms = extract_ms;
        r.tried_place_recognition = tried;
        return r;
    };
    Frame frame;
    frame.index = index_++;
    frame.stamp = stamp;
    extractor_.extract(grey, frame.features);
    index_features(ctx_, frame);
    frame.reset_matches();
    extract_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();

    // Measured only on a failing frame (and now and then on a good one, for the reference).
    std::optional<double> detail;
    auto blurred = [&] {
        if (!detail)
            detail = feature::fine_detail(grey);
        return sharp_reference_ > 0 && *detail < options_.blurred_share * sharp_reference_;
    };
    constexpr const char* kBlurred = "image blurred: moving too fast to see";
    if (static_cast<int>(frame.features.size()) < options_.min_features) {
        if (cv::mean(grey)[0] < options_.min_mean_intensity)
            return finish(lose("too dark to see"));
        if (blurred())
            return finish(lose(kBlurred));
        return finish(lose("no texture in view (" + std::to_string(frame.features.size()) + " features)"));
    }

    LocalizationResult r;
    const bool had_pose = last_.has_value();
    bool tracked = had_pose && track(frame, r);
    if (tracked && r.inliers < options_.sudden_drop_below &&
        r.inliers < options_.sudden_drop_share * last_inliers_)
        tracked = false;  // not this pose; place recognition below may find the right one
    const bool slowed = !had_pose && failed_searches_ >= options_.failures_before_slowing &&
                        (failed_searches_ - options_.failures_before_slowing) % options_.search_stride != 0;
    if (slowed) {
        ++failed_searches_;
        return finish(lose("place not recognized in the map"));
    }
    if (!tracked || r.inliers < options_.min_inliers_localized) {
        // Not (well) tracked: ask place recognition, which can also replace a weak pose.
        Frame attempt = frame;
        LocalizationResult rr;
        tried = true;
        if (relocalize(attempt, rr) && (!tracked || rr.inliers > r.inliers)) {
            frame = std::move(attempt);
            r = rr;
            tracked = true;
        }
    }
    if (!tracked || r.inliers < options_.min_inliers_tracking) {
        if (had_pose && velocity_ && dead_reckoning_ < options_.max_dead_reckoning_frames) {
            // Coast on the last motion for a moment, and say so.
            ++dead_reckoning_;
            Frame coast;
            coast.index = frame.index;
            coast.stamp = stamp;
            coast.world_to_camera = *velocity_ * readout_.last_as_read_pose();
            coast.features = last_->features;
            coast.points = last_->points;
            LocalizationResult c;
            c.state = LocalizationState::low_confidence;
            c.reason = blurred() ? std::string(kBlurred) + ": position estimated from the last movement"
                                 : "no map match: position estimated from the last movement";
            c.world_to_camera = coast.world_to_camera;
            c.reference = reference_;
            readout_.restart(coast);
            last_ = std::move(coast);
            return finish(c);
        }
        ++failed_searches_;
        if (blurred())
            return finish(lose(kBlurred));
        return finish(
            lose(had_pose ? "lost the map: no mapped place in view" : "place not recognized in the map"));
    }
    dead_reckoning_ = 0;
    failed_searches_ = 0;
    last_inliers_ = r.inliers;
    if (had_pose && !r.relocalized) {
        velocity_ = frame.world_to_camera * readout_.last_as_read_pose().inverse();
        r.inliers = readout_.correct(ctx_, map_, frame, r.inliers, options_.min_inliers_tracking);
    } else {
        readout_.restart(frame);
    }
    if (r.relocalized)
        velocity_.reset();
    r.world_to_camera = frame.world_to_camera;
    reference_ = r.reference;
    if (r.inliers < options_.min_inliers_localized) {
        r.state = LocalizationState::low_confidence;
        r.reason = "few map points matched (" + std::to_string(r.inliers) + ")";
    } else if (r.relocalized && !unconfirmed_ && !had_pose) {
        // A pose from place recognition alone is confirmed by the next frame before it is trusted.
        r.state = LocalizationState::low_confidence;
        r.reason = "place recognized, confirming";
    } else {
        r.state = LocalizationState::localized;
        if (sharp_reference_ <= 0 || ++since_sharpness_ >= options_.sharpness_every) {
            // A short memory: the reference follows the scene's own detail along the walk.
            const double d = detail ? *detail : feature::fine_detail(grey);
            sharp_reference_ = sharp_reference_ > 0 ? 0.7 * sharp_reference_ + 0.3 * d : d;
            since_sharpness_ = 0;
        }
    }
    unconfirmed_ = r.relocalized && !had_pose;
    last_ = std::move(frame);
    return finish(r);
}

bool Localizer::track(Frame& frame, LocalizationResult& r) {
    frame.world_to_camera =
        (velocity_ ? *velocity_ : Eigen::Isometry3d::Identity()) * readout_.last_as_read_pose();
    bool ok = false;
    for (double radius : {15.0, 30.0}) {
        if (match_from_frame(ctx_, map_, *last_, frame, radius) >= 20)
            break;
    }
    if (frame.matched() >= 20)
        ok = optimize_and_prune(ctx_, map_, frame) >= 10;
    if (!ok) {
        const data::Keyframe* ref = map_.keyframe(reference_);
        if (ref == nullptr || match_keyframe_brute_force(*ref, frame, 0.7) < 15)
            return false;
        frame.world_to_camera = readout_.last_as_read_pose();
        if (optimize_and_prune(ctx_, map_, frame) < 10)
            return false;
    }
    const LocalMapResult local = track_local_map(ctx_, map_, frame, {reference_});
    r.inliers = local.inliers;
    r.reference = local.reference != data::kNone ? local.reference : reference_;
    r.relocalized = false;
    return true;
}

bool Localizer::relocalize(Frame& frame, LocalizationResult& r) {
    const place::BowVector bow = vocabulary_.transform(frame.features.descriptors);
    std::vector<data::KeyframeId> candidates;
    for (const auto& c : database_.query(bow, options_.place_candidates))
        candidates.push_back(c.keyframe);
    frame.reset_matches();
    const auto found = relocalize_against(ctx_, map_, frame, candidates, options_.relocalization_min_inliers);
    if (!found)
        return false;
    const LocalMapResult local = track_local_map(ctx_, map_, frame, {*found});
    if (local.inliers < options_.min_inliers_localized)
        return false;  // a weak guess is no fix
    r.inliers = local.inliers;
    r.reference = local.reference != data::kNone ? local.reference : *found;
    r.relocalized = true;
    return true;
}

}  // namespace blindnav::slam
