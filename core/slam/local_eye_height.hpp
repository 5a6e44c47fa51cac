#pragma once
// The eye height in the local adjustment while recording (slam/eye_height.hpp says why the height
// holds a monocular map's scale). The final adjustment repairs a scale that jumped at a fast turn
// when enough floor lies beneath the keyframes after the jump, and not otherwise (the realistic
// preset's square seed 2, 2026-12-24); held while recording, each new window is kept at the height
// the route had before it, so the jump is not made in the first place.
//
// Off by default (RecorderOptions::local_eye_height_sigma says what it gained and lost).
//
// Per map segment (each has its own coordinates): once the segment has a floor, its "up" is fitted
// (and fitted again as the segment grows), and the shared height of each local adjustment starts
// at, and is held near, the median of the heights the last adjustments solved.

#include <deque>
#include <map>
#include <set>
#include <vector>

#include <Eigen/Core>

#include "core/data/map.hpp"
#include "core/slam/eye_height.hpp"
#include "core/slam/map_maintenance.hpp"

namespace blindnav::slam {

struct LocalEyeHeightOptions {
    double sigma = 0.02;        // of each keyframe's height (EyeHeightOptions::sigma); 0 = off
    double prior_sigma = 0.01;  // of the window's shared height against the route's before it
    int min_keyframes = 10;     // in the segment before its floor is fitted
    // And the segment's keyframes must have walked this many camera heights: a map made while the
    // helper stood or turned on the spot has no path to tell "up" by, and a floor fitted then (a
    // table, the foot of a wall) would be held for the rest of the route (realistic preset, square
    // seed 4: the map's scale 3 times off).
    double min_walk_heights = 4;
    // The floor's "up" is fitted again when the segment has grown by this share, or by this many
    // keyframes, whichever comes first (a fit costs about the segment's size, so not every time).
    double refit_growth = 0.5;
    int refit_keyframes = 30;
    int running = 5;  // solved heights whose median the next window is held at
};

struct LocalEyeHeightStats {
    int adjustments = 0;  // local adjustments with height terms
    int floor_fits = 0;
};

class LocalEyeHeight {
  public:
    explicit LocalEyeHeight(const LocalEyeHeightOptions& options = {}) : options_(options) {}

    bool enabled() const { return options_.sigma > 0; }
    // The floor mapped beneath the keyframes of a window of `segment`, before they got there (by
    // the keyframes up to EyeHeightOptions::time_window seconds before each): points a window's
    // own keyframes, which look ahead, do not see, so a local bundle has them only when asked
    // (prepare_bundle's extra points). They tie each keyframe's height to the scale the route had
    // where its floor was mapped. Nothing while the segment has no floor. The caller holds the lock.
    std::vector<data::PointId> floor_beneath(const data::Map& map, const std::set<data::KeyframeId>& window,
                                             int segment);
    // Adds the height terms to a local bundle prepared for a keyframe of `segment` (the caller holds
    // the map lock). False (and nothing added) while the segment has no floor.
    bool add_terms(const data::Map& map, PreparedBundle& bundle, int segment);
    // After the bundle (with terms from add_terms) was solved: its height joins the running ones.
    void solved(int segment, const PreparedBundle& bundle);
    // Starts the segment's floor from one known already (else it is fitted from the map once the
    // segment has min_keyframes); "up" is still fitted again as the segment grows.
    void start(int segment, const EyeHeightFloor& floor, std::size_t keyframes);
    // The height the segment's next window is held at, map units; 0 while it has no floor.
    double height(int segment) const;
    const LocalEyeHeightStats& stats() const { return stats_; }

  private:
    struct SegmentFloor {
        Eigen::Vector3d up = Eigen::Vector3d::UnitY();
        std::size_t fitted_at = 0;   // the segment's keyframes when "up" was last fitted
        std::deque<double> heights;  // solved by the last adjustments, map units
    };
    // The segment's floor, fitted (again) when due; nullptr while it has none.
    SegmentFloor* floor_of(const data::Map& map, int segment);

    EyeHeightOptions terms_options() const;

    LocalEyeHeightOptions options_;
    std::map<int, SegmentFloor> floors_;
    std::map<int, std::size_t> tried_at_;  // keyframes of a segment without a floor at the last fit
    LocalEyeHeightStats stats_;
};

}  // namespace blindnav::slam
