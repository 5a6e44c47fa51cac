#pragma once
// Renders the synthetic world from any camera pose: a scanline rasterizer with a depth buffer,
// perspective-correct texturing and trilinear mip filtering. Deterministic: the same pose gives
// the same bytes. One core renders 640x480 well above real time (see make bench).

#include <Eigen/Geometry>
#include <opencv2/core/mat.hpp>

#include "core/camera/pinhole_camera.hpp"
#include "core/sim/world.hpp"

namespace blindnav::sim {

struct RenderTarget {
    cv::Mat bgr;            // CV_8UC3, the image
    cv::Mat surface_ids;    // CV_16UC1: 0 where nothing was drawn, else 1 + surface index
    cv::Mat inverse_depth;  // CV_32FC1: 1 / (depth along the optical axis), 0 for the background
};

class Renderer {
  public:
    // The world must outlive the renderer. A camera with distortion renders the ideal image and
    // then warps it through the distortion model. With `supersampling` > 1 the colour is drawn at
    // that many times the resolution and averaged down (a box filter in the image, as a sensor
    // integrates light); the depth and surface buffers stay at the camera's pixels. Mip filtering
    // alone blurs evenly in the texture, which on walls and floor seen at a slant is lopsided in the
    // image and shifts corners towards the far side (issue 4, note of 2026-12-17).
    Renderer(const World& world, const camera::PinholeCamera& camera, int supersampling = 1);

    // `gain` scales brightness (exposure). Reuses the buffers of `target`.
    void render(const Eigen::Isometry3d& camera_to_world, RenderTarget& target, float gain = 1.0f) const;
    cv::Mat render(const Eigen::Isometry3d& camera_to_world) const;

    const camera::PinholeCamera& camera() const { return camera_; }

  private:
    void render_ideal(const Eigen::Isometry3d& camera_to_world, RenderTarget& target, float gain) const;
    // Draws every surface with `camera` into `target`; without colour only depth and ids.
    void draw_pass(const camera::PinholeCamera& camera, const Eigen::Isometry3d& camera_to_world,
                   RenderTarget& target, float gain, bool colour) const;
    void draw_background(const camera::PinholeCamera& camera, const Eigen::Matrix3d& ray_matrix, cv::Mat& bgr,
                         float gain) const;
    void draw_surface(std::size_t index, const camera::PinholeCamera& camera,
                      const Eigen::Isometry3d& camera_to_world, const Eigen::Matrix3d& ray_matrix,
                      RenderTarget& target, float gain, bool colour) const;

    const World& world_;
    camera::PinholeCamera camera_;
    int supersampling_ = 1;
    camera::PinholeCamera fine_camera_;  // the camera at `supersampling_` times the resolution
    mutable RenderTarget fine_;          // scratch for the supersampled colour
    cv::Mat map_x_, map_y_;              // distortion warp (empty without distortion)
    mutable RenderTarget ideal_;         // scratch for the distortion warp
};

}  // namespace blindnav::sim
