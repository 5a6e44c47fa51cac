// `blindnav record`: builds a route map from a camera sequence (the sighted helper's walk).

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>
#include <string>
#include <thread>

#include <nlohmann/json.hpp>

#include "core/camera/camera_settings.hpp"
#include "core/common/error.hpp"
#include "core/io/image_sequence.hpp"
#include "core/io/trajectory_io.hpp"
#include "core/session/recording.hpp"
#include "core/session/route_session.hpp"
#include "core/slam/aligned_error_model.hpp"
#include "core/slam/recorder.hpp"
#include "tools/cli/commands.hpp"
#include "tools/cli/progress.hpp"
#include "tools/cli/recorder_research_options.hpp"

namespace blindnav::cli {
namespace {

struct RecordArgs {
    std::string camera, images, map_out, traj_out, kf_traj_out;
    double fps = 0;
    double eye_height = 1.6;  // only to say in metres where the route has a gap
    bool sequential = false;
    bool no_loop_closing = false;
    bool real_time = false;
    RecorderResearchArgs research;
};

io::Trajectory to_trajectory(const std::vector<std::pair<Timestamp, Eigen::Isometry3d>>& poses) {
    io::Trajectory t;
    for (const auto& [stamp, pose] : poses)
        t.push_back({stamp.seconds(), pose});
    return t;
}

void run(const RecordArgs& a) {
    camera::CameraSettings settings = camera::load_camera_settings(a.camera);
    if (a.fps > 0)
        settings.fps = a.fps;  // the recorder spaces keyframes in time
    if (!a.map_out.empty()) {
        // Found out now, not after a long walk.
        const auto dir = std::filesystem::path(a.map_out).parent_path();
        if (!dir.empty() && !std::filesystem::is_directory(dir))
            throw Error(a.map_out + ": folder " + dir.string() + " does not exist");
    }
    auto seq = io::open_image_sequence(a.images, {.fps = settings.fps});
    slam::Recorder recorder(
        settings, a.research.applied_to({.sequential = a.sequential, .loop_closing = !a.no_loop_closing}));
    Progress progress("record");
    const auto start = std::chrono::steady_clock::now();
    std::size_t frames = 0;
    slam::TrackingState last_state = slam::TrackingState::initializing;
    std::string last_note;
    int loops_said = 0, merges_said = 0;
    std::optional<double> first_t;
    double most_late_ms = 0;  // --real-time: the latest a frame was taken after its time
    while (auto img = seq->next()) {
        if (img->grey.cols != settings.camera.width() || img->grey.rows != settings.camera.height()) {
            throw Error(img->origin + ": image is " + std::to_string(img->grey.cols) + "x" +
                        std::to_string(img->grey.rows) + " but " + a.camera + " says " +
                        std::to_string(settings.camera.width()) + "x" +
                        std::to_string(settings.camera.height()));
        }
        if (a.real_time) {
            // As a camera delivers them: frame k is not given before its time since the first frame.
            // A frame late already is not waited for (the device would drop it; here it is only late).
            if (!first_t)
                first_t = img->t;
            const auto due = start + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                         std::chrono::duration<double>(img->t - *first_t));
            std::this_thread::sleep_until(due);
            // How far behind the camera tracking ran: a device's capture ring holds a few frames.
            most_late_ms = std::max(
                most_late_ms,
                std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - due).count());
        }
        const slam::FrameRecord& r = recorder.process(img->grey, Timestamp::from_seconds(img->t));
        ++frames;
        if (recorder.merges() > merges_said) {
            merges_said = recorder.merges();
            std::cerr << "record: frame " << r.index
                      << ": map segments joined (the new segment saw a place the route had mapped)\n";
        }
        if (recorder.loops() > loops_said) {
            loops_said = recorder.loops();
            std::cerr << "record: frame " << r.index
                      << ": loop closed (the walk is back at a mapped place)\n";
        }
        // Say when the state changes, and why it is not tracking.
        if (r.state != last_state || (r.state != slam::TrackingState::ok && r.note != last_note)) {
            std::cerr << "record: frame " << r.index << " " << slam::to_string(r.state)
                      << (r.note.empty() ? "" : " (" + r.note + ")") << "\n";
            last_state = r.state;
            last_note = r.note;
        }
        progress.update(frames, std::max(frames, seq->size()));
    }
    // Seconds without a progress line otherwise: the adjustment of the whole map.
    std::cerr << "record: the sequence has ended; adjusting the whole map\n";
    const auto walked = std::chrono::steady_clock::now();
    recorder.finish();
    if (a.real_time)
        std::cerr << "record: at the camera's pace, frames were taken at most " << most_late_ms
                  << " ms after their time\n";
    std::cerr << "record: map adjusted and frames solved again in "
              << std::chrono::duration<double>(std::chrono::steady_clock::now() - walked).count()
              << " s (the adjustment " << recorder.final_adjustment().seconds << " s)\n";
    const slam::SegmentReport& segments = recorder.segments();
    if (segments.dropped > 0)
        std::cerr << "record: warning: " << segments.dropped
                  << " map segment(s) never joined the route: " << segments.frames_dropped
                  << " frames are left out of the map (the route has a gap there: record it again)\n";
    if (segments.unjoined > 0) {
        std::cerr << "record: warning: " << segments.unjoined
                  << " map segment(s) never joined the route; the map keeps the route in parts\n";
        try {
            for (const std::string& gap : session::gap_sentences(
                     session::route_plan(recorder.map(), a.eye_height, false, "the recording")))
                std::cerr << "record: " << gap << "\n";
        } catch (const Error& e) {
            std::cerr << "record: " << session::route_gaps(recorder.map())
                      << " gap(s) in the route, where is unknown: " << e.what() << "\n";
        }
        if (!a.traj_out.empty())
            std::cerr << "record: " << a.traj_out << " holds the frames of the largest part only (the others "
                      << "have coordinates of their own)\n";
    }
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    // One set of coordinates per file: those of the largest segment when the parts never met.
    if (!a.traj_out.empty())
        io::write_tum(a.traj_out,
                      to_trajectory(recorder.trajectory(segments.unjoined > 0 ? segments.largest : -1)));
    if (!a.kf_traj_out.empty())
        io::write_tum(a.kf_traj_out, to_trajectory(recorder.keyframe_trajectory()));
    std::uintmax_t map_bytes = 0;
    if (!a.map_out.empty()) {
        const session::SavedMap saved = session::save_recording(recorder, settings, a.map_out);
        std::cerr << "record: place recognition vocabulary of " << saved.words << " words trained in "
                  << saved.vocabulary_seconds << " s\n";
        map_bytes = saved.bytes;
        std::cerr << "record: map written to " << a.map_out << "\n";
    }
    nlohmann::ordered_json j;
    j["frames"] = frames;
    j["tracked"] =
        std::count_if(recorder.frames().begin(), recorder.frames().end(),
                      [](const slam::FrameRecord& f) { return f.state == slam::TrackingState::ok; });
    j["keyframes"] = recorder.map().keyframe_count();
    j["map_points"] = recorder.map().point_count();
    j["loops"] = recorder.loops();
    j["segments"] = {{"started", segments.started},     {"merged", segments.merged},
                     {"abandoned", segments.abandoned}, {"unjoined", segments.unjoined},
                     {"dropped", segments.dropped},     {"frames_dropped", segments.frames_dropped}};
    j["seconds"] = seconds;
    j["fps"] = frames / seconds;
    j["map_bytes"] = map_bytes;
    const auto& m = recorder.mapping_stats();
    std::vector<double> track, extract;
    for (const auto& f : recorder.frames()) {
        track.push_back(f.track_ms);
        extract.push_back(f.extract_ms);
    }
    std::sort(track.begin(), track.end());
    std::sort(extract.begin(), extract.end());
    std::cerr << "record: tracking median " << (track.empty() ? 0 : track[track.size() / 2])
              << " ms/frame (extraction " << (extract.empty() ? 0 : extract[extract.size() / 2])
              << "); mapping " << m.keyframes_processed << " keyframes: triangulate " << m.triangulate_ms
              << " ms, fuse " << m.fuse_ms << " ms, bundle adjustment " << m.bundle_ms << " ms, culling "
              << m.cull_ms << " ms in total; " << m.points_created << " points created, " << m.points_culled
              << " culled, " << m.keyframes_culled << " keyframes culled; local adjustments skipped "
              << m.bundles_skipped << ", cut short " << m.bundles_interrupted << "; frame poses solved again "
              << "against the final map " << recorder.refined_frames() << "\n";
    // How alike real tracks' aligned errors run (see core/slam/aligned_error_model.hpp).
    const slam::AlignedErrorStats aligned = slam::measure_aligned_errors(recorder.context(), recorder.map());
    std::cerr << "record: aligned observations against the map: RMS " << aligned.rms
              << " level sigmas, lag-1 correlation along tracks " << aligned.lag1_correlation << " ("
              << aligned.observations << " observations)\n";
    // Which weight of aligned observations the final adjustment kept, and why (final_adjustment.hpp).
    const slam::FinalAdjustment& fa = recorder.final_adjustment();
    std::cerr << "record: final adjustment with aligned observations at sigma " << fa.aligned_sigma;
    if (fa.spread_default && fa.spread_candidate)
        std::cerr << " (the floor's height drifts " << 100 * *fa.spread_default << " % at sigma "
                  << recorder.context().aligned_sigma << ", " << 100 * *fa.spread_candidate
                  << " % at the other)\n";
    else if (fa.spread_default || fa.spread_candidate)
        std::cerr << " (the default: the floor could be measured under only one of the two)\n";
    else
        std::cerr << " (the default: the floor could not be measured, or no other weight was tried)\n";
    std::cout << j.dump() << std::endl;
}

}  // namespace

void add_record_command(CLI::App& app) {
    auto a = std::make_shared<RecordArgs>();
    CLI::App* cmd = app.add_subcommand("record", "build a route map from a camera sequence");
    cmd->add_option("--camera", a->camera, "camera settings (ORB-SLAM or OpenCV YAML)")->required();
    cmd->add_option("--images", a->images, "image sequence (TUM, KITTI, EuRoC, folder or video)")->required();
    cmd->add_option("--map-out", a->map_out, "route map to write");
    cmd->add_option("--eye-height", a->eye_height,
                    "camera height above the floor, metres (says gaps in metres)")
        ->check(CLI::Range(0.5, 2.5));
    cmd->add_option("--traj-out", a->traj_out, "every tracked frame, TUM form (camera-to-world, map frame)");
    cmd->add_option("--kf-traj-out", a->kf_traj_out, "keyframes, TUM form");
    cmd->add_option("--fps", a->fps, "frame rate of a plain image folder");
    cmd->add_flag("--sequential", a->sequential, "run mapping in the calling thread (repeatable results)");
    cmd->add_flag("--real-time", a->real_time,
                  "feed frames at the sequence's own pace, as the camera would (threaded mapping then gets "
                  "the time it has on the device; without it frames come as fast as tracking takes them)");
    cmd->add_flag("--no-loop-closing", a->no_loop_closing,
                  "do not close loops (to measure what closing gives)");
    add_recorder_research_options(cmd, a->research);
    cmd->callback([a] { run(*a); });
}

}  // namespace blindnav::cli
