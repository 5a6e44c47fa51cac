#pragma once
// Two walks of one scene with exact ground truth: `record` (the sighted helper on the centre line,
// no obstacles) and `navigate` (another head motion, a start up to 0.3 m off, sideways excursions
// and obstacles), each with per-frame labels computed from the geometry.

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "core/camera/camera_settings.hpp"
#include "core/camera/pinhole_camera.hpp"
#include "core/geometry/polyline.hpp"
#include "core/sim/camera_effects.hpp"
#include "core/sim/materials.hpp"
#include "core/sim/renderer.hpp"
#include "core/sim/scene_spec.hpp"
#include "core/sim/walker.hpp"
#include "core/sim/world.hpp"

namespace blindnav::sim {

enum class Pass { record, navigate };
const char* to_string(Pass pass);

struct SimCamera {
    int width = 640, height = 480;
    double fx = 525, fy = 525;
    double fps = 30;
    camera::Distortion distortion;  // optional radial distortion (k1, k2)
    // Colour drawn at this many times the resolution and averaged down (see Renderer), as a sensor
    // integrates light over its pixels. At 1 the renderer's mip filter alone moves corners on
    // slanted walls and floor inward by 0.1-0.2 px, and a map shrinks as the walk goes forward.
    int supersampling = 2;

    camera::PinholeCamera pinhole() const;
};

struct ObstacleInView {
    int obstacle = 0;       // index into the scene's obstacles
    double distance_m = 0;  // horizontal, from the camera centre to the nearest point of the board
    int visible_pixels = 0;
    cv::Rect box;  // bounding box of its visible pixels
};

// Labels of one frame. Angles are positive when the route lies to the walker's right.
struct FrameLabel {
    double lateral_m = 0;           // ground-plane distance from the recorded path
    double signed_lateral_m = 0;    // > 0 when the walker is right of the recorded path
    bool off_route = false;         // lateral_m > 0.60
    double angle_to_route_deg = 0;  // to the recorded path 1.5 m ahead, relative to the heading
    double route_s = 0;             // progress along the recorded path, metres
    std::vector<ObstacleInView> obstacles;
};

struct RenderedFrame {
    double t = 0;
    cv::Mat bgr;
    Eigen::Isometry3d camera_to_world;
    FrameLabel label;
};

class Simulation {
  public:
    Simulation(SceneSpec spec, SimCamera camera, const PhotoLibrary& photos, EffectSettings effects = {});

    const SceneSpec& spec() const { return spec_; }
    const SimCamera& camera() const { return camera_; }
    // The camera as a calibration file gives it: intrinsics, distortion, frame rate and the
    // rolling shutter's readout (core/camera/camera_settings.hpp).
    camera::CameraSettings camera_settings() const;
    const WalkPlan& plan(Pass pass) const { return pass == Pass::record ? record_plan_ : navigate_plan_; }
    const std::vector<WalkSample>& samples(Pass pass) const {
        return pass == Pass::record ? record_samples_ : navigate_samples_;
    }
    const World& world(Pass pass) const { return pass == Pass::record ? record_world_ : navigate_world_; }
    const std::vector<Obstacle>& obstacles() const { return navigate_world_.obstacles; }
    // The record pass's camera centres in the ground plane: the route the labels refer to.
    const geometry::Polyline2d& recorded_path() const { return recorded_path_; }

    std::size_t frame_count(Pass pass) const { return samples(pass).size(); }
    // What comes between the lens and the world in a pass (EffectSettings), with its times.
    const std::vector<Occlusion>& occlusions(Pass pass) const {
        return (pass == Pass::record ? record_effects_ : navigate_effects_).occlusions();
    }
    // Renders frame i of a pass with camera effects and labels. Not thread-safe (reuses buffers).
    RenderedFrame frame(Pass pass, std::size_t i);

    // Ideal image (no effects) from any pose, e.g. for a closed-loop walker.
    cv::Mat render(Pass pass, const Eigen::Isometry3d& camera_to_world) const;
    // Labels for any pose: route_s_hint bounds the search along the recorded path (loops).
    FrameLabel label(const Eigen::Isometry3d& camera_to_world, double route_s_hint,
                     const RenderTarget* rendered) const;

  private:
    SceneSpec spec_;
    SimCamera camera_;
    WalkPlan record_plan_, navigate_plan_;
    std::vector<WalkSample> record_samples_, navigate_samples_;
    World record_world_, navigate_world_;
    geometry::Polyline2d recorded_path_;
    std::unique_ptr<Renderer> record_renderer_, navigate_renderer_;
    CameraEffects record_effects_, navigate_effects_;
    RenderTarget target_;
};

}  // namespace blindnav::sim
