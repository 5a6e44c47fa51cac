#pragma once
// A 3D point of the map: position (world frame), the keyframe features that observe it, a
// representative descriptor, and the distances from which it can be recognized.

#include <cstdint>
#include <limits>
#include <map>

#include <Eigen/Core>

#include "core/data/ids.hpp"
#include "core/feature/features.hpp"

namespace blindnav::data {

class MapPoint {
  public:
    MapPoint(PointId id, const Eigen::Vector3d& position, KeyframeId first_keyframe)
        : id_(id), position_(position), first_keyframe_(first_keyframe) {}

    PointId id() const { return id_; }
    const Eigen::Vector3d& position() const { return position_; }
    void set_position(const Eigen::Vector3d& p) { position_ = p; }
    KeyframeId first_keyframe() const { return first_keyframe_; }

    const std::map<KeyframeId, int>& observations() const { return observations_; }
    void add_observation(KeyframeId kf, int feature) {
        observations_[kf] = feature;
        ++observations_version_;
    }
    void erase_observation(KeyframeId kf) {
        observations_.erase(kf);
        ++observations_version_;
    }
    int observation_count() const { return static_cast<int>(observations_.size()); }

    const feature::Descriptor& descriptor() const { return descriptor_; }
    void set_descriptor(const feature::Descriptor& d) {
        descriptor_ = d;
        medoid_version_ = kNoMedoid;
    }
    // The medoid of the observations' descriptors (Map::update_point_appearance), remembered with
    // the observations it was taken over: it is recomputed only when they change, because after a
    // bundle adjustment only the geometry (normal, distances) does (the medoid was 4 % of
    // recording time on KITTI 07, most of it for unchanged points).
    void set_medoid_descriptor(const feature::Descriptor& d) {
        descriptor_ = d;
        medoid_version_ = observations_version_;
    }
    bool medoid_current() const { return medoid_version_ == observations_version_; }
    const Eigen::Vector3d& normal() const { return normal_; }  // mean viewing direction (unit)
    void set_normal(const Eigen::Vector3d& n) { normal_ = n; }
    double min_distance() const { return min_distance_; }
    double max_distance() const { return max_distance_; }
    void set_distance_range(double lo, double hi) {
        min_distance_ = lo;
        max_distance_ = hi;
    }
    // Pyramid level at which a feature of this point is expected from distance d.
    int predict_level(double d, double scale_factor, int levels) const;

    // Tracking statistics: how often the point was in view versus actually matched.
    void increase_visible(int n = 1) { visible_ += n; }
    void increase_found(int n = 1) { found_ += n; }
    double found_ratio() const { return static_cast<double>(found_) / visible_; }
    int visible() const { return visible_; }
    int found() const { return found_; }
    void set_counts(int visible, int found) {
        visible_ = visible;
        found_ = found;
    }

    bool bad() const { return bad_; }
    void set_bad() { bad_ = true; }
    // Triangulated by local mapping and not yet through its keyframe's local adjustment: tracking
    // leaves it out (see LocalMapper::process). Not saved: a finished map has none.
    bool provisional() const { return provisional_; }
    void set_provisional(bool p) { provisional_ = p; }

  private:
    PointId id_;
    Eigen::Vector3d position_;
    KeyframeId first_keyframe_;
    std::map<KeyframeId, int> observations_;
    static constexpr std::uint64_t kNoMedoid = std::numeric_limits<std::uint64_t>::max();
    std::uint64_t observations_version_ = 0;  // counts changes of observations_
    std::uint64_t medoid_version_ = kNoMedoid;
    feature::Descriptor descriptor_{};
    Eigen::Vector3d normal_ = Eigen::Vector3d::UnitZ();
    double min_distance_ = 0, max_distance_ = 1e9;
    int visible_ = 1, found_ = 1;
    bool bad_ = false;
    bool provisional_ = false;
};

}  // namespace blindnav::data
