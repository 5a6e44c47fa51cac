#include "tests/support/map_fixture.hpp"

#include <cmath>
#include <random>

namespace blindnav::test {

camera::CameraSettings fixture_settings() {
    camera::CameraSettings s;
    s.camera =
        camera::PinholeCamera(525, 525, 319.5, 239.5, 640, 480, camera::Distortion{0.01, -0.002, 0, 0, 0});
    s.fps = 30;
    s.source = "fixture";
    return s;
}

void build_fixture_map(data::Map& map, int keyframes, int points, unsigned seed) {
    const camera::CameraSettings s = fixture_settings();
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> u(0, 1);
    std::vector<Eigen::Vector3d> world;
    for (int i = 0; i < points; ++i) {
        const double side = (i % 2 == 0) ? -1.0 : 1.0;  // two walls, x = -1 and x = +1
        world.emplace_back(side * (1.0 + 0.05 * u(rng)), -1.0 + 2.0 * u(rng),
                           2.0 + (6.0 + 0.3 * keyframes) * u(rng));
    }
    std::vector<feature::Descriptor> appearance(world.size());
    for (auto& d : appearance) {
        for (auto& word : d)
            word = rng();
    }
    std::vector<double> scales(static_cast<std::size_t>(s.orb.n_levels));
    for (std::size_t l = 0; l < scales.size(); ++l)
        scales[l] = std::pow(s.orb.scale_factor, static_cast<double>(l));

    std::vector<std::vector<std::pair<int, int>>> seen(world.size());  // point -> (keyframe, feature)
    std::vector<data::KeyframeId> kf_ids;
    for (int k = 0; k < keyframes; ++k) {
        Eigen::Isometry3d camera_to_world = Eigen::Isometry3d::Identity();
        camera_to_world.linear() = Eigen::AngleAxisd(0.02 * k, Eigen::Vector3d::UnitY()).toRotationMatrix();
        camera_to_world.translation() = Eigen::Vector3d(0.01 * k, 0, 0.3 * k);
        const Eigen::Isometry3d world_to_camera = camera_to_world.inverse();
        feature::Features f;
        for (std::size_t i = 0; i < world.size(); ++i) {
            const Eigen::Vector3d pc = world_to_camera * world[i];
            if (pc.z() < 0.5)
                continue;
            const Eigen::Vector2d ideal(s.camera.fx() * pc.x() / pc.z() + s.camera.cx(),
                                        s.camera.fy() * pc.y() / pc.z() + s.camera.cy());
            const Eigen::Vector2d px = s.camera.project(pc);
            if (!s.camera.in_image(px, 2))
                continue;
            const int level = static_cast<int>(i % 4);
            cv::KeyPoint kp(static_cast<float>(px.x()), static_cast<float>(px.y()),
                            static_cast<float>(31.0 * std::pow(s.orb.scale_factor, level)),
                            static_cast<float>(360.0 * u(rng)), 0.0f, level);
            feature::Descriptor d = appearance[i];
            d[static_cast<std::size_t>(k % 4)] ^= (1ull << (k * 7 % 64));  // a little per-view noise
            if (pc.z() > 8.0)
                continue;  // beyond what ORB would find
            // Undistorted from the keypoint as stored (float), exactly as the map loader derives it.
            f.keypoints.push_back(kp);
            const cv::Point2f& stored = f.keypoints.back().pt;
            const Eigen::Vector2d undistorted =
                s.camera.undistorted_pixel(Eigen::Vector2d(stored.x, stored.y));
            if ((undistorted - ideal).norm() > 0.01) {  // the camera model must agree
                f.keypoints.pop_back();
                continue;
            }
            seen[i].emplace_back(k, static_cast<int>(f.keypoints.size()) - 1);
            f.undistorted.push_back(undistorted);
            f.descriptors.push_back(d);
        }
        kf_ids.push_back(map.add_keyframe(static_cast<std::uint64_t>(k * 5),
                                          Timestamp::from_ns(1'000'000'000LL + k * 166'666'667LL),
                                          std::move(f), world_to_camera, s.camera.width(), s.camera.height())
                             .id());
    }
    for (std::size_t i = 0; i < world.size(); ++i) {
        if (seen[i].size() < 2)
            continue;
        data::MapPoint& p = map.add_point(world[i], kf_ids[static_cast<std::size_t>(seen[i].front().first)]);
        for (const auto& [k, feature] : seen[i])
            map.associate(kf_ids[static_cast<std::size_t>(k)], static_cast<std::size_t>(feature), p.id());
        p.set_counts(3 + static_cast<int>(i % 5), 2 + static_cast<int>(i % 3));
        map.update_point_appearance(p.id(), scales);
    }
    for (data::KeyframeId id : kf_ids)
        map.update_covisibility(id);
}

}  // namespace blindnav::test
