#include "core/slam/map_tracking.hpp"

#include <algorithm>
#include <map>
#include <set>

#include <absl/container/flat_hash_set.h>

#include <opencv2/calib3d.hpp>
#include <opencv2/core/eigen.hpp>

#include "core/match/matcher.hpp"
#include "core/optimize/pose_optimizer.hpp"

namespace blindnav::slam {

std::optional<Eigen::Vector2d> pixel_in_image(const SlamContext& ctx,
                                              const Eigen::Isometry3d& world_to_camera,
                                              const Eigen::Vector3d& point) {
    const Eigen::Vector3d pc = world_to_camera * point;
    if (pc.z() <= 0)
        return std::nullopt;
    const camera::PinholeCamera& cam = ctx.camera;
    const Eigen::Vector2d px(cam.fx() * pc.x() / pc.z() + cam.cx(), cam.fy() * pc.y() / pc.z() + cam.cy());
    if (px.x() < 0 || px.y() < 0 || px.x() >= ctx.width || px.y() >= ctx.height)
        return std::nullopt;
    return px;
}

int optimize_and_prune(const SlamContext& ctx, const data::Map& map, Frame& frame) {
    std::vector<optimize::PoseObservation> obs;
    std::vector<std::size_t> feature_of;
    for (std::size_t i = 0; i < frame.points.size(); ++i) {
        if (frame.points[i] == data::kNone)
            continue;
        const data::MapPoint* p = map.point(frame.points[i]);
        if (p == nullptr) {
            frame.points[i] = data::kNone;
            continue;
        }
        const int level = frame.features.keypoints[i].octave;
        obs.push_back({frame.features.undistorted[i], p->position(),
                       1.0 / ctx.level_sigma2[static_cast<std::size_t>(level)], false});
        feature_of.push_back(i);
    }
    if (obs.size() < 10)
        return 0;
    const int inliers = optimize::optimize_pose(ctx.camera, obs, frame.world_to_camera);
    for (std::size_t k = 0; k < obs.size(); ++k) {
        if (obs[k].outlier)
            frame.points[feature_of[k]] = data::kNone;
    }
    return inliers;
}

int match_from_frame(const SlamContext& ctx, const data::Map& map, const Frame& last, Frame& frame,
                     double radius) {
    frame.reset_matches();
    std::vector<match::ProjectedPoint> pts;
    for (std::size_t i = 0; i < last.points.size(); ++i) {
        const data::MapPoint* p = map.point(last.points[i]);
        if (p == nullptr)
            continue;
        const auto px = pixel_in_image(ctx, frame.world_to_camera, p->position());
        if (!px)
            continue;
        const int level = last.features.keypoints[i].octave;
        pts.push_back({p->id(), *px, level, p->descriptor(),
                       radius * ctx.level_scales[static_cast<std::size_t>(level)]});
    }
    return match::match_by_projection(frame.features, frame.grid, pts, frame.points, 0.9);
}

int match_keyframe_brute_force(const data::Keyframe& kf, Frame& frame, double ratio) {
    frame.reset_matches();
    std::vector<std::pair<int, int>> pairs;
    std::vector<int> best_for(frame.features.size(), 256), owner(frame.features.size(), -1);
    for (std::size_t i = 0; i < kf.features().size(); ++i) {
        if (kf.point(i) == data::kNone)
            continue;
        int best = 256, second = 256, best_j = -1;
        for (std::size_t j = 0; j < frame.features.size(); ++j) {
            const int d = feature::hamming(kf.features().descriptors[i], frame.features.descriptors[j]);
            if (d < best) {
                second = best;
                best = d;
                best_j = static_cast<int>(j);
            } else if (d < second) {
                second = d;
            }
        }
        if (best_j < 0 || best > match::kThresholdLow || best > ratio * second)
            continue;
        if (best >= best_for[static_cast<std::size_t>(best_j)])
            continue;
        best_for[static_cast<std::size_t>(best_j)] = best;
        owner[static_cast<std::size_t>(best_j)] = static_cast<int>(i);
    }
    for (std::size_t j = 0; j < owner.size(); ++j) {
        if (owner[j] >= 0)
            pairs.emplace_back(owner[j], static_cast<int>(j));
    }
    match::keep_consistent_rotation(kf.features(), frame.features, pairs);
    for (const auto& [i, j] : pairs)
        frame.points[static_cast<std::size_t>(j)] = kf.point(static_cast<std::size_t>(i));
    return static_cast<int>(pairs.size());
}

std::optional<data::KeyframeId> relocalize_against(const SlamContext& ctx, const data::Map& map, Frame& frame,
                                                   const std::vector<data::KeyframeId>& candidates,
                                                   int min_inliers) {
    for (data::KeyframeId id : candidates) {
        const data::Keyframe* kf = map.keyframe(id);
        if (kf == nullptr || match_keyframe_brute_force(*kf, frame, 0.75) < min_inliers)
            continue;
        std::vector<cv::Point3f> object;
        std::vector<cv::Point2f> image;
        std::vector<std::size_t> feature_of;
        for (std::size_t j = 0; j < frame.points.size(); ++j) {
            const data::MapPoint* p = map.point(frame.points[j]);
            if (p == nullptr)
                continue;
            object.emplace_back(static_cast<float>(p->position().x()), static_cast<float>(p->position().y()),
                                static_cast<float>(p->position().z()));
            image.emplace_back(static_cast<float>(frame.features.undistorted[j].x()),
                               static_cast<float>(frame.features.undistorted[j].y()));
            feature_of.push_back(j);
        }
        if (static_cast<int>(object.size()) < min_inliers)
            continue;
        cv::Mat k_cv, rvec, tvec;
        cv::eigen2cv(ctx.camera.K(), k_cv);
        std::vector<int> inliers;
        if (!cv::solvePnPRansac(object, image, k_cv, cv::noArray(), rvec, tvec, false, 300, 4.0f, 0.99,
                                inliers, cv::SOLVEPNP_EPNP) ||
            static_cast<int>(inliers.size()) < min_inliers) {
            continue;
        }
        cv::Mat r_cv;
        cv::Rodrigues(rvec, r_cv);
        Eigen::Matrix3d r;
        Eigen::Vector3d t;
        cv::cv2eigen(r_cv, r);
        cv::cv2eigen(tvec, t);
        frame.world_to_camera.linear() = r;
        frame.world_to_camera.translation() = t;
        std::vector<bool> keep(frame.points.size(), false);
        for (int i : inliers)
            keep[feature_of[static_cast<std::size_t>(i)]] = true;
        for (std::size_t j = 0; j < frame.points.size(); ++j) {
            if (!keep[j])
                frame.points[j] = data::kNone;
        }
        if (optimize_and_prune(ctx, map, frame) >= min_inliers)
            return id;
    }
    return std::nullopt;
}

LocalMapResult track_local_map(const SlamContext& ctx, const data::Map& map, Frame& frame,
                               const std::vector<data::KeyframeId>& extra_keyframes) {
    LocalMapResult result;
    // Local keyframes: those sharing points with the frame, and their best neighbours.
    std::map<data::KeyframeId, int> sharing;
    for (data::PointId id : frame.points) {
        if (const data::MapPoint* p = map.point(id)) {
            for (const auto& [kf, f] : p->observations())
                ++sharing[kf];
        }
    }
    std::set<data::KeyframeId> local(extra_keyframes.begin(), extra_keyframes.end());
    int best_count = 0;
    for (const auto& [kf, n] : sharing) {
        local.insert(kf);
        if (n > best_count) {
            best_count = n;
            result.reference = kf;
        }
    }
    for (const auto& [kf, n] : sharing) {
        if (local.size() >= 80)
            break;
        if (const data::Keyframe* k = map.keyframe(kf)) {
            for (data::KeyframeId nb : k->best_covisible(10))
                local.insert(nb);
        }
    }

    // The hot loop of tracking (tens of thousands of point references per frame, each point seen
    // from several local keyframes): flat containers.
    std::vector<data::PointId> already(frame.points.begin(), frame.points.end());
    std::sort(already.begin(), already.end());
    auto is_already = [&already](data::PointId id) {
        return std::binary_search(already.begin(), already.end(), id);
    };
    std::vector<match::ProjectedPoint> pts;
    const Eigen::Vector3d centre = frame.world_to_camera.inverse().translation();
    absl::flat_hash_set<data::PointId> seen;
    seen.reserve(local.size() * 1024);
    for (data::KeyframeId kf_id : local) {
        const data::Keyframe* kf = map.keyframe(kf_id);
        if (kf == nullptr)
            continue;
        for (data::PointId id : kf->points()) {
            if (id == data::kNone || !seen.insert(id).second || is_already(id))
                continue;
            const data::MapPoint* p = map.point(id);
            if (p == nullptr || p->provisional())
                continue;
            const auto px = pixel_in_image(ctx, frame.world_to_camera, p->position());
            if (!px)
                continue;
            const Eigen::Vector3d ray = p->position() - centre;
            const double dist = ray.norm();
            if (dist < 0.8 * p->min_distance() || dist > 1.2 * p->max_distance())
                continue;
            const double view_cos = ray.dot(p->normal()) / dist;
            if (view_cos < 0.5)
                continue;
            result.in_view.push_back(id);
            const int level = p->predict_level(dist, ctx.scale_factor, ctx.levels());
            const double radius =
                (view_cos > 0.998 ? 2.5 : 4.0) * ctx.level_scales[static_cast<std::size_t>(level)];
            pts.push_back({id, *px, level, p->descriptor(), radius});
        }
    }
    match::match_by_projection(frame.features, frame.grid, pts, frame.points, 0.8);
    result.inliers = optimize_and_prune(ctx, map, frame);
    for (data::PointId id : frame.points) {
        if (id != data::kNone && !is_already(id))
            result.newly_matched.push_back(id);
    }
    return result;
}

}  // namespace blindnav::slam
