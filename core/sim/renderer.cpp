#include "core/sim/renderer.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>

#include <opencv2/imgproc.hpp>

namespace blindnav::sim {
namespace {

constexpr double kNearPlane = 0.02;  // metres

// log2 for mip selection: exponent plus a quadratic fit of the mantissa (error < 0.01).
inline float fast_log2(float x) {
    std::uint32_t bits;
    std::memcpy(&bits, &x, sizeof bits);
    const float exponent = static_cast<float>(static_cast<int>(bits >> 23) - 127);
    bits = (bits & 0x007FFFFFu) | 0x3F800000u;
    float m;
    std::memcpy(&m, &bits, sizeof m);
    return exponent + (-0.34484843f * m + 2.02466578f) * m - 0.67487759f;
}

// Bilinear sample of one mip level at level-0 texel coordinates (s, t), clamped at the borders.
template <int C>
inline void sample_level(const cv::Mat& level, float scale, float s, float t, float* out) {
    const int w = level.cols, h = level.rows;
    float x = s * scale - 0.5f, y = t * scale - 0.5f;
    x = std::clamp(x, 0.0f, static_cast<float>(w - 1));
    y = std::clamp(y, 0.0f, static_cast<float>(h - 1));
    const int x0 = std::min(static_cast<int>(x), std::max(0, w - 2));
    const int y0 = std::min(static_cast<int>(y), std::max(0, h - 2));
    const float fx = x - static_cast<float>(x0), fy = y - static_cast<float>(y0);
    const int dx = w > 1 ? C : 0;
    const std::size_t step = h > 1 ? level.step[0] : 0;
    const std::uint8_t* p =
        level.data + static_cast<std::size_t>(y0) * level.step[0] + static_cast<std::size_t>(x0) * C;
    for (int c = 0; c < C; ++c) {
        const float top = p[c] + fx * (static_cast<float>(p[c + dx]) - p[c]);
        const float bottom = p[step + c] + fx * (static_cast<float>(p[step + c + dx]) - p[step + c]);
        out[c] = top + fy * (bottom - top);
    }
}

// Trilinear sample for a texel footprint^2 of `footprint2`.
template <int C>
inline void sample(const MipTexture& tex, float s, float t, float footprint2, float* out) {
    if (footprint2 <= 1.0f) {
        sample_level<C>(tex.level(0), 1.0f, s, t, out);
        return;
    }
    const float lod = std::min(0.5f * fast_log2(footprint2), static_cast<float>(tex.level_count() - 1));
    const int l0 = static_cast<int>(lod);
    const float f = lod - static_cast<float>(l0);
    const float scale0 = 1.0f / static_cast<float>(1 << l0);
    sample_level<C>(tex.level(l0), scale0, s, t, out);
    if (f > 0.01f && l0 + 1 < tex.level_count()) {
        float next[C];
        sample_level<C>(tex.level(l0 + 1), scale0 * 0.5f, s, t, next);
        for (int c = 0; c < C; ++c)
            out[c] += f * (next[c] - out[c]);
    }
}

struct Vertex {
    double x, y;  // pixel
};

// Clips a polygon given in camera coordinates against z >= near and projects it.
int clip_and_project(const std::array<Eigen::Vector3d, 4>& in, const camera::PinholeCamera& cam,
                     std::array<Vertex, 8>& out) {
    std::array<Eigen::Vector3d, 8> clipped;
    int n = 0;
    for (int i = 0; i < 4; ++i) {
        const Eigen::Vector3d& a = in[static_cast<std::size_t>(i)];
        const Eigen::Vector3d& b = in[static_cast<std::size_t>((i + 1) % 4)];
        const bool a_in = a.z() >= kNearPlane, b_in = b.z() >= kNearPlane;
        if (a_in)
            clipped[static_cast<std::size_t>(n++)] = a;
        if (a_in != b_in) {
            const double u = (kNearPlane - a.z()) / (b.z() - a.z());
            clipped[static_cast<std::size_t>(n++)] = a + u * (b - a);
        }
    }
    for (int i = 0; i < n; ++i) {
        const Eigen::Vector3d& p = clipped[static_cast<std::size_t>(i)];
        out[static_cast<std::size_t>(i)] = {cam.fx() * p.x() / p.z() + cam.cx(),
                                            cam.fy() * p.y() / p.z() + cam.cy()};
    }
    return n;
}

}  // namespace

Renderer::Renderer(const World& world, const camera::PinholeCamera& camera, int supersampling)
    : world_(world), camera_(camera), supersampling_(std::max(1, supersampling)) {
    // Pixel x of the camera covers fine pixels s*x .. s*x + s - 1, whose centres average to
    // s*x + (s - 1)/2: hence the fine principal point.
    const double s = supersampling_;
    fine_camera_ = camera::PinholeCamera(s * camera.fx(), s * camera.fy(), s * camera.cx() + (s - 1) / 2,
                                         s * camera.cy() + (s - 1) / 2, supersampling_ * camera.width(),
                                         supersampling_ * camera.height());
    if (!camera.distortion().is_zero()) {
        // For each output (distorted) pixel, where it lies in the ideal pinhole image.
        map_x_.create(camera.height(), camera.width(), CV_32F);
        map_y_.create(camera.height(), camera.width(), CV_32F);
        for (int y = 0; y < camera.height(); ++y) {
            for (int x = 0; x < camera.width(); ++x) {
                const Eigen::Vector2d u = camera.undistorted_pixel({x, y});
                map_x_.at<float>(y, x) = static_cast<float>(u.x());
                map_y_.at<float>(y, x) = static_cast<float>(u.y());
            }
        }
    }
}

cv::Mat Renderer::render(const Eigen::Isometry3d& camera_to_world) const {
    RenderTarget target;
    render(camera_to_world, target);
    return target.bgr;
}

void Renderer::render(const Eigen::Isometry3d& camera_to_world, RenderTarget& target, float gain) const {
    if (map_x_.empty()) {
        render_ideal(camera_to_world, target, gain);
        return;
    }
    render_ideal(camera_to_world, ideal_, gain);
    cv::remap(ideal_.bgr, target.bgr, map_x_, map_y_, cv::INTER_LINEAR, cv::BORDER_REPLICATE);
    cv::remap(ideal_.surface_ids, target.surface_ids, map_x_, map_y_, cv::INTER_NEAREST,
              cv::BORDER_REPLICATE);
    cv::remap(ideal_.inverse_depth, target.inverse_depth, map_x_, map_y_, cv::INTER_NEAREST,
              cv::BORDER_REPLICATE);
}

void Renderer::render_ideal(const Eigen::Isometry3d& camera_to_world, RenderTarget& target,
                            float gain) const {
    if (supersampling_ == 1) {
        draw_pass(camera_, camera_to_world, target, gain, true);
        return;
    }
    draw_pass(fine_camera_, camera_to_world, fine_, gain, true);
    cv::resize(fine_.bgr, target.bgr, cv::Size(camera_.width(), camera_.height()), 0, 0, cv::INTER_AREA);
    draw_pass(camera_, camera_to_world, target, gain, false);
}

void Renderer::draw_pass(const camera::PinholeCamera& camera, const Eigen::Isometry3d& camera_to_world,
                         RenderTarget& target, float gain, bool colour) const {
    const int w = camera.width(), h = camera.height();
    if (colour)
        target.bgr.create(h, w, CV_8UC3);
    target.surface_ids.create(h, w, CV_16UC1);
    target.inverse_depth.create(h, w, CV_32FC1);
    target.surface_ids.setTo(0);
    target.inverse_depth.setTo(0);
    // pixel -> world ray
    const Eigen::Matrix3d ray_matrix = camera_to_world.linear() * camera.K().inverse();
    if (colour)
        draw_background(camera, ray_matrix, target.bgr, gain);
    for (std::size_t i = 0; i < world_.surfaces.size(); ++i) {
        draw_surface(i, camera, camera_to_world, ray_matrix, target, gain, colour);
    }
}

void Renderer::draw_background(const camera::PinholeCamera& camera, const Eigen::Matrix3d& ray_matrix,
                               cv::Mat& bgr, float gain) const {
    // Sky shade by elevation of the ray through the row's centre.
    for (int y = 0; y < bgr.rows; ++y) {
        const Eigen::Vector3d ray = (ray_matrix * Eigen::Vector3d(camera.cx(), y, 1)).normalized();
        const float u = static_cast<float>(std::clamp(ray.y(), 0.0, 1.0));
        const Eigen::Vector3f c =
            gain * (world_.background_bottom + u * (world_.background_top - world_.background_bottom));
        const cv::Vec3b v(cv::saturate_cast<uchar>(c.x()), cv::saturate_cast<uchar>(c.y()),
                          cv::saturate_cast<uchar>(c.z()));
        bgr.row(y).setTo(cv::Scalar(v[0], v[1], v[2]));
    }
}

void Renderer::draw_surface(std::size_t index, const camera::PinholeCamera& camera,
                            const Eigen::Isometry3d& camera_to_world, const Eigen::Matrix3d& ray_matrix,
                            RenderTarget& target, float gain, bool colour) const {
    const Surface& s = world_.surfaces[index];
    const Eigen::Vector3d c = camera_to_world.translation();
    const Eigen::Matrix3d world_to_camera = camera_to_world.linear().transpose();
    const Eigen::Vector3d n = s.normal();
    const double k = n.dot(s.origin - c);  // signed distance of the plane from the camera
    if (std::abs(k) < 1e-9) {
        return;  // seen edge-on
    }
    std::array<Eigen::Vector3d, 4> corners;
    for (int i = 0; i < 4; ++i)
        corners[static_cast<std::size_t>(i)] = world_to_camera * (s.corner(i) - c);
    std::array<Vertex, 8> poly;
    const int count = clip_and_project(corners, camera, poly);
    if (count < 3) {
        return;
    }
    double ymin = 1e18, ymax = -1e18, xmin = 1e18, xmax = -1e18;
    for (int i = 0; i < count; ++i) {
        ymin = std::min(ymin, poly[static_cast<std::size_t>(i)].y);
        ymax = std::max(ymax, poly[static_cast<std::size_t>(i)].y);
        xmin = std::min(xmin, poly[static_cast<std::size_t>(i)].x);
        xmax = std::max(xmax, poly[static_cast<std::size_t>(i)].x);
    }
    const int w = camera.width(), h = camera.height();
    const int y_begin = std::max(0, static_cast<int>(std::ceil(ymin)));
    const int y_end = std::min(h - 1, static_cast<int>(std::floor(ymax)));
    if (y_begin > y_end || xmax < 0 || xmin > w - 1) {
        return;
    }

    // Linear forms over the homogeneous pixel p = (x, y, 1):
    //   W(p) = n . ray(p);  depth = k / W;  s = S(p) / W;  t = T(p) / W   (texels)
    const double rho = s.texels_per_metre;
    const Eigen::Vector3d form_w = ray_matrix.transpose() * n;
    const Eigen::Vector3d form_s =
        rho * ((c - s.origin).dot(s.u_axis) * form_w + k * (ray_matrix.transpose() * s.u_axis));
    const Eigen::Vector3d form_t =
        rho * ((c - s.origin).dot(s.v_axis) * form_w + k * (ray_matrix.transpose() * s.v_axis));
    const float inv_k = static_cast<float>(1.0 / k);
    const float wx = static_cast<float>(form_w.x()), wy = static_cast<float>(form_w.y());
    const float sx = static_cast<float>(form_s.x()), sy = static_cast<float>(form_s.y());
    const float tx = static_cast<float>(form_t.x()), ty = static_cast<float>(form_t.y());

    const MipTexture& tex = world_.textures[static_cast<std::size_t>(s.texture)];
    const float tint[3] = {gain * s.tint.x(), gain * s.tint.y(), gain * s.tint.z()};
    const std::uint16_t id = static_cast<std::uint16_t>(index + 1);

    for (int y = y_begin; y <= y_end; ++y) {
        double xl = 1e18, xr = -1e18;
        for (int i = 0; i < count; ++i) {
            const Vertex& a = poly[static_cast<std::size_t>(i)];
            const Vertex& b = poly[static_cast<std::size_t>((i + 1) % count)];
            if ((a.y <= y && b.y >= y) || (b.y <= y && a.y >= y)) {
                if (a.y == b.y) {
                    xl = std::min({xl, a.x, b.x});
                    xr = std::max({xr, a.x, b.x});
                } else {
                    const double x = a.x + (y - a.y) * (b.x - a.x) / (b.y - a.y);
                    xl = std::min(xl, x);
                    xr = std::max(xr, x);
                }
            }
        }
        const int x_begin = std::max(0, static_cast<int>(std::ceil(xl)));
        const int x_end = std::min(w - 1, static_cast<int>(std::floor(xr)));
        if (x_begin > x_end)
            continue;

        const Eigen::Vector3d p0(x_begin, y, 1);
        float fw = static_cast<float>(form_w.dot(p0));
        float fs = static_cast<float>(form_s.dot(p0));
        float ft = static_cast<float>(form_t.dot(p0));
        std::uint8_t* out = target.bgr.ptr<std::uint8_t>(y) + 3 * x_begin;
        float* zbuf = target.inverse_depth.ptr<float>(y) + x_begin;
        std::uint16_t* ids = target.surface_ids.ptr<std::uint16_t>(y) + x_begin;
        for (int x = x_begin; x <= x_end; ++x, fw += wx, fs += sx, ft += tx, out += 3, ++zbuf, ++ids) {
            const float inv_depth = fw * inv_k;
            if (!(inv_depth > *zbuf))
                continue;
            if (!colour) {
                *zbuf = inv_depth;
                *ids = id;
                continue;
            }
            const float rw = 1.0f / fw;
            const float su = fs * rw, tv = ft * rw;
            // Texel footprint of this pixel from the derivatives of s and t (for the mip level).
            const float dsdx = (sx - su * wx) * rw, dtdx = (tx - tv * wx) * rw;
            const float dsdy = (sy - su * wy) * rw, dtdy = (ty - tv * wy) * rw;
            const float footprint2 = std::max(dsdx * dsdx + dtdx * dtdx, dsdy * dsdy + dtdy * dtdy);
            float v[3];
            if (tex.channels() == 1) {
                sample<1>(tex, su, tv, footprint2, v);
                out[0] = cv::saturate_cast<std::uint8_t>(v[0] * tint[0]);
                out[1] = cv::saturate_cast<std::uint8_t>(v[0] * tint[1]);
                out[2] = cv::saturate_cast<std::uint8_t>(v[0] * tint[2]);
            } else {
                sample<3>(tex, su, tv, footprint2, v);
                out[0] = cv::saturate_cast<std::uint8_t>(v[0] * gain);
                out[1] = cv::saturate_cast<std::uint8_t>(v[1] * gain);
                out[2] = cv::saturate_cast<std::uint8_t>(v[2] * gain);
            }
            *zbuf = inv_depth;
            *ids = id;
        }
    }
}

}  // namespace blindnav::sim
