#pragma once
// Obstacles followed from one detector run to the next. A single run can be wrong in two ways that a
// walker would hear: the detector sees a person in a floor tile for one frame, or a detection is
// placed at a fifth of its distance (features matched wrongly during a turn). A track is warned of
// only once it has been seen twice in a short time, and it stands where the median of its last
// placements puts it, so one bad run neither starts a warning nor moves one.

#include <deque>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace blindnav::guidance {

struct TrackOptions {
    double gate_m = 0.8;        // a placement this near a track's position continues it
    double forget_s = 1.0;      // a track not seen for this long is dropped
    int confirm_hits = 2;       // seen this many times (within forget_s of each other) to be warned of
    std::size_t median_of = 3;  // the track's position: component-wise median of its last placements
};

struct TrackedObstacle {
    int id = 0;
    bool confirmed = false;
    Eigen::Vector2d ground = Eigen::Vector2d::Zero();  // filtered position, ground metres
};

class ObstacleTracks {
  public:
    explicit ObstacleTracks(TrackOptions options = {}) : options_(options) {}

    // One detector run at time t: the ground positions of its placed detections. Returns, for each,
    // the track it continues or starts (same order).
    std::vector<TrackedObstacle> update(double t, const std::vector<Eigen::Vector2d>& placements);

    void clear() { tracks_.clear(); }
    std::size_t size() const { return tracks_.size(); }

  private:
    struct Track {
        int id = 0;
        double last_t = 0;
        int hits = 0;
        std::deque<Eigen::Vector2d> placements;  // newest last
        Eigen::Vector2d position() const;
    };
    TrackOptions options_;
    std::vector<Track> tracks_;
    int next_id_ = 1;
};

}  // namespace blindnav::guidance
