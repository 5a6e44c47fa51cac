#pragma once
// Trajectories (timestamped camera-to-world poses) in the three forms the evaluation tools of the
// field use: TUM ("t tx ty tz qx qy qz qw"), KITTI (3x4 row-major per line, times in a separate
// file) and EuRoC ground-truth CSV ("t_ns, px, py, pz, qw, qx, qy, qz, ...").

#include <string>
#include <vector>

#include <Eigen/Geometry>

namespace blindnav::io {

struct StampedPose {
    double t = 0;  // seconds
    Eigen::Isometry3d camera_to_world = Eigen::Isometry3d::Identity();
};
using Trajectory = std::vector<StampedPose>;

enum class TrajectoryFormat { automatic, tum, kitti, euroc };

TrajectoryFormat parse_trajectory_format(const std::string& name);  // "auto", "tum", "kitti", "euroc"

// Reads a trajectory. KITTI files carry no timestamps: `kitti_times` names the times file; when it
// is empty, a "times.txt" beside the poses is used, else the frame index counts as seconds.
// Format `automatic` decides from the extension (.csv: EuRoC) and the number of values per line
// (8: TUM, 12: KITTI). Rotations are re-orthonormalized; a matrix far from a rotation, a zero
// quaternion or a non-finite value is an error naming file and line.
Trajectory read_trajectory(const std::string& path, TrajectoryFormat format = TrajectoryFormat::automatic,
                           const std::string& kitti_times = "");

void write_tum(const std::string& path, const Trajectory& trajectory);
// Writes poses to `path` and, when `times_path` is not empty, their timestamps there.
void write_kitti(const std::string& path, const Trajectory& trajectory, const std::string& times_path = "");
void write_euroc(const std::string& path, const Trajectory& trajectory);

}  // namespace blindnav::io
