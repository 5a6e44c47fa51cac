#include "tools/cli/truth_check.hpp"

#include <algorithm>
#include <cmath>
#include <map>

#include "core/common/error.hpp"
#include "core/eval/trajectory_error.hpp"
#include "core/optimize/bundle_adjuster.hpp"
#include "core/sim/renderer.hpp"

namespace blindnav::cli {
namespace {

double ate_rmse(const io::Trajectory& truth, const io::Trajectory& estimate) {
    return estimate.size() < 3 ? -1 : eval::absolute_trajectory_error(truth, estimate, {}).stats.rmse;
}

double median_of(std::vector<double> v) {
    if (v.empty())
        return 0;
    std::nth_element(v.begin(), v.begin() + static_cast<long>(v.size() / 2), v.end());
    return v[v.size() / 2];
}

}  // namespace

TruthCheck check_against_truth(const sim::Simulation& simulation, const data::Map& map,
                               const Sim3& estimate_to_truth, const std::vector<double>& level_sigma2) {
    const camera::PinholeCamera cam = simulation.camera().pinhole();
    // Keypoints are undistorted pixels; the depth is looked up in the rendered (distorted) image.
    if (!cam.distortion().is_zero())
        throw Error("truth check: needs a camera without distortion");
    const auto& samples = simulation.samples(sim::Pass::record);
    const sim::Renderer renderer(simulation.world(sim::Pass::record), cam);
    sim::RenderTarget target;
    const Sim3 to_map = estimate_to_truth.inverse();

    // True poses, and each point's true position from the first keyframe that saw it.
    struct TruePoint {
        Eigen::Vector3d world;
        data::KeyframeId source;
    };
    std::map<data::PointId, TruePoint> truth;
    std::map<data::KeyframeId, Eigen::Isometry3d> true_pose;  // camera-to-world, truth frame
    const std::vector<data::KeyframeId> order = map.keyframes_in_order();
    for (data::KeyframeId id : order) {
        const data::Keyframe* kf = map.keyframe(id);
        const Eigen::Isometry3d pose = samples.at(kf->frame_index()).camera_to_world;
        true_pose[id] = pose;
        renderer.render(pose, target);
        for (std::size_t i = 0; i < kf->points().size(); ++i) {
            const data::PointId pid = kf->point(i);
            if (pid == data::kNone || truth.count(pid) != 0 || map.point(pid) == nullptr)
                continue;
            const Eigen::Vector2d& uv = kf->features().undistorted[i];
            const int u = static_cast<int>(std::lround(uv.x())), v = static_cast<int>(std::lround(uv.y()));
            if (u < 0 || v < 0 || u >= target.inverse_depth.cols || v >= target.inverse_depth.rows)
                continue;
            const float inverse_depth = target.inverse_depth.at<float>(v, u);
            if (inverse_depth <= 0)
                continue;  // the sky
            const Eigen::Vector3d ray((uv.x() - cam.cx()) / cam.fx(), (uv.y() - cam.cy()) / cam.fy(), 1.0);
            truth[pid] = {pose * (ray / inverse_depth), id};
        }
    }

    TruthCheck out;
    out.points = static_cast<int>(truth.size());
    std::vector<std::vector<double>> errors(level_sigma2.size());
    std::size_t observations = 0, beyond = 0;
    optimize::BaProblem ba;
    std::map<data::KeyframeId, std::size_t> camera_index;
    std::map<data::PointId, std::size_t> point_index;
    for (data::KeyframeId id : order) {
        camera_index[id] = ba.cameras.size();
        ba.cameras.push_back({to_map.apply(true_pose[id]).inverse(), id == order.front()});
    }
    for (const auto& [pid, tp] : truth) {
        point_index[pid] = ba.points.size();
        ba.points.push_back(to_map.apply(tp.world));
    }
    double frame_mean2 = 0, frame_expected2 = 0;
    int frames = 0;
    for (data::KeyframeId id : order) {
        const data::Keyframe* kf = map.keyframe(id);
        const Eigen::Isometry3d world_to_camera = true_pose[id].inverse();
        Eigen::Vector2d frame_sum = Eigen::Vector2d::Zero();
        double frame_sum2 = 0;
        int frame_count = 0;
        for (std::size_t i = 0; i < kf->points().size(); ++i) {
            const auto it = truth.find(kf->point(i));
            if (it == truth.end())
                continue;
            const auto level = static_cast<std::size_t>(kf->features().keypoints[i].octave);
            const Eigen::Vector2d& pixel = kf->features().undistorted[i];
            ba.observations.push_back(
                {camera_index[id], point_index[it->first], pixel, 1.0 / level_sigma2[level], false});
            if (it->second.source == id)
                continue;  // its own truth
            const Eigen::Vector3d pc = world_to_camera * it->second.world;
            const Eigen::Vector2d ev =
                pc.z() > 0 ? Eigen::Vector2d(pixel - cam.project(pc)) : Eigen::Vector2d(1e9, 0);
            const double e = ev.norm();
            errors[level].push_back(e);
            ++observations;
            if (e >= 3 * std::sqrt(level_sigma2[level])) {
                ++beyond;
                continue;
            }
            frame_sum += ev;
            frame_sum2 += ev.squaredNorm();
            ++frame_count;
        }
        if (frame_count >= 20) {
            const double n = frame_count;
            frame_mean2 += (frame_sum / n).squaredNorm();
            frame_expected2 += frame_sum2 / (n * n);
            ++frames;
        }
    }
    if (frames > 0) {
        out.frame_mean_error_px = std::sqrt(frame_mean2 / frames);
        out.frame_mean_expected_px = std::sqrt(frame_expected2 / frames);
    }
    for (const auto& e : errors)
        out.median_error_px.push_back(median_of(e));
    out.share_beyond_3_sigma =
        observations == 0 ? 0 : static_cast<double>(beyond) / static_cast<double>(observations);

    io::Trajectory true_keyframes, recorded;
    for (data::KeyframeId id : order) {
        const data::Keyframe* kf = map.keyframe(id);
        true_keyframes.push_back({kf->stamp().seconds(), true_pose[id]});
        recorded.push_back({kf->stamp().seconds(), kf->camera_to_world()});
    }
    out.keyframe_ate_m = ate_rmse(true_keyframes, recorded);
    // 50 iterations: from the truth, the adjustment converges within about 20.
    if (!optimize::bundle_adjust(cam, ba, {50, true, nullptr})) {
        out.truth_start_ate_m = -1;
        return out;
    }
    io::Trajectory adjusted = recorded;
    for (std::size_t i = 0; i < adjusted.size(); ++i)
        adjusted[i].camera_to_world = ba.cameras[i].world_to_camera.inverse();
    out.truth_start_ate_m = ate_rmse(true_keyframes, adjusted);
    return out;
}

}  // namespace blindnav::cli
