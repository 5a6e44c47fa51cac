#include "core/slam/observation_aligner.hpp"

#include "core/feature/pyramid_coordinates.hpp"
#include "core/match/patch_alignment.hpp"

namespace blindnav::slam {
ObservationAligner::ObservationAligner(const SlamContext& context, std::size_t window)
    : ctx_(context), window_(window) {}

void ObservationAligner::align(data::Map& map, data::KeyframeId current,
                               const std::vector<data::KeyframeId>& keyframes) {
    const data::KeyframeId oldest = current - static_cast<data::KeyframeId>(window_);
    release_old(map, oldest);
    std::vector<data::KeyframeId> all{current};
    all.insert(all.end(), keyframes.begin(), keyframes.end());
    for (data::KeyframeId id : all) {
        data::Keyframe* kf = map.keyframe(id);
        if (kf != nullptr && !kf->bad() && kf->pyramid() && id >= oldest)
            align_keyframe(map, *kf, oldest);
    }
}

void ObservationAligner::release_old(data::Map& map, data::KeyframeId oldest) {
    for (data::KeyframeId id : map.keyframes_in_order()) {
        if (data::Keyframe* kf = map.keyframe(id); id < oldest && kf != nullptr)
            kf->set_pyramid(nullptr);
    }
    // Nothing older is looked at again: forget what was tried there.
    tried_.erase(tried_.begin(), tried_.lower_bound({oldest, 0}));
    aligned_.erase(aligned_.begin(), aligned_.lower_bound({oldest, 0}));
}

void ObservationAligner::align_keyframe(data::Map& map, data::Keyframe& kf, data::KeyframeId oldest) {
    const camera::PinholeCamera& cam = ctx_.camera;
    const std::vector<cv::Mat>& levels = *kf.pyramid();
    const cv::Mat& full = levels.front();
    std::vector<data::Keyframe::RefinedPosition> moves;
    for (std::size_t i = 0; i < kf.points().size(); ++i) {
        const data::MapPoint* point = map.point(kf.point(i));
        if (point == nullptr || point->bad() || !tried_.insert({kf.id(), i}).second)
            continue;
        // The reference: among the point's first view and the views aligned already, within the
        // window, the one that saw it from the most alike direction.
        const data::KeyframeId first = point->observations().begin()->first;  // ids grow with time
        const Eigen::Vector3d direction = (point->position() - kf.centre()).normalized();
        const data::Keyframe* ref = nullptr;
        std::size_t ref_feature = 0;
        double best = -2;
        for (const auto& [okf, feature] : point->observations()) {
            const auto f = static_cast<std::size_t>(feature);
            if (okf == kf.id() || okf < oldest || (okf != first && aligned_.count({okf, f}) == 0))
                continue;
            const data::Keyframe* other = map.keyframe(okf);
            if (other == nullptr || other->bad() || !other->pyramid())
                continue;
            const double alike = direction.dot((point->position() - other->centre()).normalized());
            if (alike > best) {
                best = alike;
                ref = other;
                ref_feature = f;
            }
        }
        if (ref == nullptr)
            continue;
        const Eigen::Vector3d in_ref = ref->world_to_camera() * point->position();
        if (in_ref.z() <= 0)
            continue;
        // The warp: the reference pixel's neighbourhood on a plane facing the reference camera at
        // the point's depth, seen from this keyframe; from image as read to image as read (through
        // the lens and the rows' times of each view, ctx_.image).
        const Eigen::Isometry3d ref_to_cur = kf.world_to_camera() * ref->world_to_camera().inverse();
        const camera::ImageModel& image = ctx_.image;
        const auto to_current = [&](const Eigen::Vector2d& ref_image_px) {
            const Eigen::Vector2d u = image.to_ideal(ref_image_px, ref->angular_velocity());
            const Eigen::Vector3d x =
                ref_to_cur * Eigen::Vector3d((u.x() - cam.cx()) / cam.fx() * in_ref.z(),
                                             (u.y() - cam.cy()) / cam.fy() * in_ref.z(), in_ref.z());
            return image.to_image(
                Eigen::Vector2d(cam.fx() * x.x() / x.z() + cam.cx(), cam.fy() * x.y() / x.z() + cam.cy()),
                kf.angular_velocity());
        };
        const Eigen::Vector2d ref_px =
            image.to_image(ref->features().undistorted[ref_feature], ref->angular_velocity());
        const Eigen::Vector2d centre = to_current(ref_px);
        constexpr double kStep = 2.0;  // pixels, finite difference
        Eigen::Matrix2d full_affine;
        full_affine.col(0) = (to_current(ref_px + Eigen::Vector2d(kStep, 0)) - centre) / kStep;
        full_affine.col(1) = (to_current(ref_px + Eigen::Vector2d(0, kStep)) - centre) / kStep;
        const auto ref_level = static_cast<std::size_t>(ref->features().keypoints[ref_feature].octave);
        const auto cur_level = static_cast<std::size_t>(kf.features().keypoints[i].octave);
        const cv::Mat& ref_img = ref->pyramid()->at(ref_level);
        const cv::Mat& cur_img = levels.at(cur_level);
        if (ref_img.empty() || cur_img.empty())
            continue;
        // In level pixels: reference level -> full image -> current level.
        const cv::Size size = full.size();
        const Eigen::Matrix2d affine =
            feature::level_ratio(size, cur_img.size()).cwiseInverse().asDiagonal() * full_affine *
            feature::level_ratio(size, ref_img.size()).asDiagonal();
        Eigen::Vector2d cur_px = feature::full_to_level(
            image.to_image(kf.features().undistorted[i], kf.angular_velocity()), size, cur_img.size());
        // A mismatch keeps its detected position: on real roads it is more often a wrong warp (a
        // surface far from facing the camera) than a wrong match.
        if (match::align_patch(ref_img, feature::full_to_level(ref_px, size, ref_img.size()), affine, cur_img,
                               cur_px) == match::PatchAlignment::aligned) {
            aligned_.insert({kf.id(), i});
            const Eigen::Vector2d at = feature::level_to_full(cur_px, size, cur_img.size());
            if (image.identity()) {
                moves.push_back({i, at, at});
            } else {
                // As the map file derives it on loading: from the keypoint as stored (floats).
                const Eigen::Vector2d stored(static_cast<float>(at.x()), static_cast<float>(at.y()));
                moves.push_back({i, stored, image.to_ideal(stored, kf.angular_velocity())});
            }
        }
    }
    kf.refine_positions(moves);
}

}  // namespace blindnav::slam
