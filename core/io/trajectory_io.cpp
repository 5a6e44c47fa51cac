#include "core/io/trajectory_io.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include <Eigen/SVD>

#include "core/common/error.hpp"
#include "core/io/text_lines.hpp"

namespace blindnav::io {
namespace {

std::string where(const std::string& path, int line) {
    return path + ":" + std::to_string(line);
}

Eigen::Quaterniond checked_quaternion(double w, double x, double y, double z, const std::string& at) {
    Eigen::Quaterniond q(w, x, y, z);
    const double n = q.norm();
    if (!(n > 1e-6)) {
        throw Error(at + ": quaternion has zero length");
    }
    if (std::abs(n - 1.0) > 0.01) {
        throw Error(at + ": quaternion is not of unit length (|q| = " + std::to_string(n) + ")");
    }
    q.normalize();
    return q;
}

// Nearest rotation (SVD), refusing matrices that are clearly not rotations. A matrix that is
// already orthonormal to the precision our own writer prints is kept as read, so that a written
// trajectory reads back and writes again to identical text.
Eigen::Matrix3d checked_rotation(const Eigen::Matrix3d& m, const std::string& at) {
    if ((m.transpose() * m - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff() < 1e-8 &&
        m.determinant() > 0) {
        return m;
    }
    const Eigen::JacobiSVD<Eigen::Matrix3d> svd(m, Eigen::ComputeFullU | Eigen::ComputeFullV);
    Eigen::Matrix3d r = svd.matrixU() * svd.matrixV().transpose();
    if (r.determinant() < 0 || (r - m).cwiseAbs().maxCoeff() > 0.01) {
        throw Error(at + ": the 3x3 part is not a rotation matrix");
    }
    return r;
}

TrajectoryFormat detect(const std::string& path) {
    if (std::filesystem::path(path).extension() == ".csv") {
        return TrajectoryFormat::euroc;
    }
    TrajectoryFormat found = TrajectoryFormat::automatic;
    bool decided = false;
    for_each_record(path, [&](const std::vector<std::string>& f, int line) {
        if (decided) {
            return;
        }
        decided = true;
        if (f.size() == 8) {
            found = TrajectoryFormat::tum;
        } else if (f.size() == 12) {
            found = TrajectoryFormat::kitti;
        } else {
            throw Error(where(path, line) + ": " + std::to_string(f.size()) +
                        " values: neither TUM (8) nor KITTI (12)");
        }
    });
    if (!decided) {
        throw Error(path + ": the trajectory is empty");
    }
    return found;
}

Trajectory read_tum(const std::string& path) {
    Trajectory out;
    for_each_record(path, [&](const std::vector<std::string>& f, int line) {
        if (f.size() != 8) {
            throw Error(where(path, line) + ": expected 8 values \"t tx ty tz qx qy qz qw\"");
        }
        double v[8];
        for (int i = 0; i < 8; ++i) {
            v[i] = parse_number(f[i], path, line);
        }
        StampedPose p;
        p.t = v[0];
        p.camera_to_world.linear() =
            checked_quaternion(v[7], v[4], v[5], v[6], where(path, line)).toRotationMatrix();
        p.camera_to_world.translation() = Eigen::Vector3d(v[1], v[2], v[3]);
        out.push_back(p);
    });
    return out;
}

Trajectory read_kitti(const std::string& path, const std::string& times_path) {
    Trajectory out;
    for_each_record(path, [&](const std::vector<std::string>& f, int line) {
        if (f.size() != 12) {
            throw Error(where(path, line) + ": expected 12 values (3x4 row-major)");
        }
        Eigen::Matrix<double, 3, 4> m;
        for (int i = 0; i < 12; ++i) {
            m(i / 4, i % 4) = parse_number(f[i], path, line);
        }
        StampedPose p;
        p.t = static_cast<double>(out.size());
        p.camera_to_world.linear() = checked_rotation(m.leftCols<3>(), where(path, line));
        p.camera_to_world.translation() = m.col(3);
        out.push_back(p);
    });
    std::string times = times_path;
    if (times.empty()) {
        const auto beside = std::filesystem::path(path).parent_path() / "times.txt";
        if (std::filesystem::exists(beside)) {
            times = beside.string();
        }
    }
    if (!times.empty()) {
        std::vector<double> stamps;
        for_each_record(times, [&](const std::vector<std::string>& f, int line) {
            stamps.push_back(parse_number(f.at(0), times, line));
        });
        if (stamps.size() < out.size()) {
            throw Error(times + ": has " + std::to_string(stamps.size()) + " timestamps for " +
                        std::to_string(out.size()) + " poses in " + path);
        }
        for (std::size_t i = 0; i < out.size(); ++i) {
            out[i].t = stamps[i];
        }
    }
    return out;
}

Trajectory read_euroc(const std::string& path) {
    Trajectory out;
    for_each_record(path, [&](const std::vector<std::string>& f, int line) {
        if (f.size() < 8) {
            throw Error(where(path, line) + ": expected at least 8 values \"t_ns,px,py,pz,qw,qx,qy,qz\"");
        }
        double v[8];
        for (int i = 0; i < 8; ++i) {
            v[i] = parse_number(f[i], path, line);
        }
        StampedPose p;
        p.t = v[0] * 1e-9;
        p.camera_to_world.linear() =
            checked_quaternion(v[4], v[5], v[6], v[7], where(path, line)).toRotationMatrix();
        p.camera_to_world.translation() = Eigen::Vector3d(v[1], v[2], v[3]);
        out.push_back(p);
    });
    return out;
}

std::FILE* open_for_writing(const std::string& path) {
    std::FILE* f = std::fopen(path.c_str(), "w");
    if (f == nullptr) {
        throw Error(path + ": cannot write");
    }
    return f;
}

void close_checked(std::FILE* f, const std::string& path) {
    const bool failed = std::ferror(f) != 0;
    if (std::fclose(f) != 0 || failed) {
        throw Error(path + ": write failed");
    }
}

// A canonical quaternion (w >= 0) so that writing the same rotation always gives the same text.
Eigen::Quaterniond canonical(const Eigen::Matrix3d& r) {
    Eigen::Quaterniond q(r);
    q.normalize();
    if (q.w() < 0) {
        q.coeffs() *= -1;
    }
    return q;
}

}  // namespace

TrajectoryFormat parse_trajectory_format(const std::string& name) {
    if (name == "auto")
        return TrajectoryFormat::automatic;
    if (name == "tum")
        return TrajectoryFormat::tum;
    if (name == "kitti")
        return TrajectoryFormat::kitti;
    if (name == "euroc")
        return TrajectoryFormat::euroc;
    throw Error("unknown trajectory format \"" + name + "\" (auto, tum, kitti, euroc)");
}

Trajectory read_trajectory(const std::string& path, TrajectoryFormat format, const std::string& kitti_times) {
    if (!std::ifstream(path).good()) {
        throw Error(path + ": cannot open trajectory");
    }
    if (format == TrajectoryFormat::automatic) {
        format = detect(path);
    }
    switch (format) {
        case TrajectoryFormat::tum:
            return read_tum(path);
        case TrajectoryFormat::kitti:
            return read_kitti(path, kitti_times);
        case TrajectoryFormat::euroc:
            return read_euroc(path);
        case TrajectoryFormat::automatic:
            break;
    }
    throw Error(path + ": unknown trajectory format");
}

void write_tum(const std::string& path, const Trajectory& trajectory) {
    std::FILE* f = open_for_writing(path);
    std::fprintf(f, "# timestamp tx ty tz qx qy qz qw (camera-to-world)\n");
    for (const StampedPose& p : trajectory) {
        const Eigen::Vector3d t = p.camera_to_world.translation();
        const Eigen::Quaterniond q = canonical(p.camera_to_world.linear());
        std::fprintf(f, "%.9f %.9f %.9f %.9f %.9f %.9f %.9f %.9f\n", p.t, t.x(), t.y(), t.z(), q.x(), q.y(),
                     q.z(), q.w());
    }
    close_checked(f, path);
}

void write_kitti(const std::string& path, const Trajectory& trajectory, const std::string& times_path) {
    std::FILE* f = open_for_writing(path);
    for (const StampedPose& p : trajectory) {
        const Eigen::Matrix<double, 3, 4> m = p.camera_to_world.matrix().topRows<3>();
        for (int i = 0; i < 12; ++i) {
            std::fprintf(f, i == 11 ? "%.9e\n" : "%.9e ", m(i / 4, i % 4));
        }
    }
    close_checked(f, path);
    if (!times_path.empty()) {
        std::FILE* t = open_for_writing(times_path);
        for (const StampedPose& p : trajectory) {
            std::fprintf(t, "%.9e\n", p.t);
        }
        close_checked(t, times_path);
    }
}

void write_euroc(const std::string& path, const Trajectory& trajectory) {
    std::FILE* f = open_for_writing(path);
    std::fprintf(f, "#timestamp [ns],p_x [m],p_y [m],p_z [m],q_w [],q_x [],q_y [],q_z []\n");
    for (const StampedPose& p : trajectory) {
        const Eigen::Vector3d t = p.camera_to_world.translation();
        const Eigen::Quaterniond q = canonical(p.camera_to_world.linear());
        std::fprintf(f, "%lld,%.9f,%.9f,%.9f,%.9f,%.9f,%.9f,%.9f\n",
                     static_cast<long long>(std::llround(p.t * 1e9)), t.x(), t.y(), t.z(), q.w(), q.x(),
                     q.y(), q.z());
    }
    close_checked(f, path);
}

}  // namespace blindnav::io
