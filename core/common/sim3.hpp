#pragma once
// A similarity transform x -> s * R * x + t: what relates a monocular map (unknown scale) to the
// world, and what aligns an estimated trajectory to ground truth.

#include <cmath>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace blindnav {

struct Sim3 {
    double scale = 1.0;
    Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
    Eigen::Vector3d translation = Eigen::Vector3d::Zero();

    Eigen::Vector3d apply(const Eigen::Vector3d& x) const { return scale * (rotation * x) + translation; }

    // Maps a camera-to-world pose of the source frame into the target frame (the rotation part
    // stays a rotation; the position is scaled).
    Eigen::Isometry3d apply(const Eigen::Isometry3d& pose) const {
        Eigen::Isometry3d out = Eigen::Isometry3d::Identity();
        out.linear() = rotation * pose.linear();
        out.translation() = apply(Eigen::Vector3d(pose.translation()));
        return out;
    }

    Sim3 inverse() const {
        Sim3 inv;
        inv.scale = 1.0 / scale;
        inv.rotation = rotation.transpose();
        inv.translation = -inv.scale * (inv.rotation * translation);
        return inv;
    }

    // (this * other).apply(x) == this->apply(other.apply(x)).
    Sim3 operator*(const Sim3& other) const {
        Sim3 c;
        c.scale = scale * other.scale;
        c.rotation = rotation * other.rotation;
        c.translation = scale * (rotation * other.translation) + translation;
        return c;
    }

    static Sim3 from_matrix(const Eigen::Matrix4d& m) {
        Sim3 s;
        const Eigen::Matrix3d sr = m.topLeftCorner<3, 3>();
        s.scale = std::cbrt(sr.determinant());
        s.rotation = sr / s.scale;
        s.translation = m.topRightCorner<3, 1>();
        return s;
    }
};

// A world-to-camera pose carried by `s` from the coordinates `s` maps from into those it maps to
// (x_to = s(x_from)): the same view, its translation in the new scale.
inline Eigen::Isometry3d carried_world_to_camera(const Eigen::Isometry3d& world_to_camera, const Sim3& s) {
    Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
    t.linear() = world_to_camera.linear() * s.rotation.transpose();
    t.translation() = s.scale * world_to_camera.translation() - t.linear() * s.translation;
    return t;
}

}  // namespace blindnav
