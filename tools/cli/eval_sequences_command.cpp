// `blindnav eval sequences`: record mode on real or foreign sequences with ground truth (TUM folders
// with groundtruth.txt, KITTI folders with groundtruth_tum.txt), repeated, with the figures issue 31
// judges SLAM by: how many frames got a pose, how soon the map existed, how many after that, and
// the ATE as a share of the walked length. Threaded mapping makes runs differ, so each sequence is
// recorded `--runs` times and every run is reported.

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <iostream>
#include <memory>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/camera/camera_settings.hpp"
#include "core/common/error.hpp"
#include "core/eval/trajectory_error.hpp"
#include "core/io/image_sequence.hpp"
#include "core/io/trajectory_io.hpp"
#include "core/slam/recorder.hpp"
#include "tools/cli/commands.hpp"
#include "tools/cli/progress.hpp"
#include "tools/cli/recorder_research_options.hpp"

namespace blindnav::cli {
namespace {

namespace fs = std::filesystem;

struct EvalSequencesArgs {
    std::vector<std::string> folders;
    int runs = 1;
    bool sequential = false;
    bool real_time = false;
    std::string traj_dir;
    // A hand over the lens: black frames from this share of the sequence, for this long (0: none).
    double blackout_at = 0.5, blackout_s = 0;
    RecorderResearchArgs research;
};

struct Sequence {
    std::string name, folder;
    camera::CameraSettings settings;
    io::Trajectory truth;
    double length_m = 0;
    std::vector<std::pair<double, cv::Mat>> images;  // decoded before the run, as a camera gives them
};

std::string find_file(const fs::path& folder, std::initializer_list<const char*> names, const char* what) {
    for (const char* n : names) {
        if (fs::exists(folder / n))
            return (folder / n).string();
    }
    std::string tried;
    for (const char* n : names)
        tried += std::string(tried.empty() ? "" : ", ") + n;
    throw Error(folder.string() + ": no " + what + " (looked for " + tried + ")");
}

double walked_length(const io::Trajectory& truth) {
    double length = 0;
    for (std::size_t i = 1; i < truth.size(); ++i)
        length +=
            (truth[i].camera_to_world.translation() - truth[i - 1].camera_to_world.translation()).norm();
    return length;
}

Sequence load_sequence(const std::string& folder) {
    Sequence s;
    s.folder = folder;
    s.name = fs::path(folder).filename().string();
    if (s.name.empty())
        s.name = fs::path(folder).parent_path().filename().string();
    s.settings = camera::load_camera_settings(find_file(folder, {"camera.yaml"}, "camera file"));
    s.truth =
        io::read_trajectory(find_file(folder, {"groundtruth.txt", "groundtruth_tum.txt"}, "ground truth"),
                            io::TrajectoryFormat::tum);
    s.length_m = walked_length(s.truth);
    auto seq = io::open_image_sequence(folder, {.fps = s.settings.fps});
    Progress progress(s.name + " reading");
    while (auto img = seq->next()) {
        s.images.emplace_back(img->t, img->grey);
        progress.update(s.images.size(), std::max(s.images.size(), seq->size()));
    }
    return s;
}

nlohmann::ordered_json record_once(const Sequence& s, int run, const EvalSequencesArgs& a) {
    slam::Recorder recorder(s.settings, a.research.applied_to({.sequential = a.sequential}));
    Progress progress(s.name + " run " + std::to_string(run));
    const auto start = std::chrono::steady_clock::now();
    const double t0 = s.images.empty() ? 0 : s.images.front().first;
    const double t_end = s.images.empty() ? 0 : s.images.back().first;
    const double dark_from = t0 + a.blackout_at * (t_end - t0), dark_to = dark_from + a.blackout_s;
    std::vector<bool> dark(s.images.size(), false);  // by frame index
    for (std::size_t i = 0; i < s.images.size(); ++i)
        dark[i] = a.blackout_s > 0 && s.images[i].first >= dark_from && s.images[i].first < dark_to;
    const cv::Mat black =
        s.images.empty() ? cv::Mat() : cv::Mat::zeros(s.images.front().second.size(), CV_8U);
    for (std::size_t i = 0; i < s.images.size(); ++i) {
        if (a.real_time) {
            std::this_thread::sleep_until(start +
                                          std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                              std::chrono::duration<double>(s.images[i].first - t0)));
        }
        const double t = s.images[i].first;
        recorder.process(dark[i] ? black : s.images[i].second, Timestamp::from_seconds(t));
        progress.update(i + 1, s.images.size());
    }
    recorder.finish();
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

    std::size_t posed = 0, posed_after_init = 0, after_init = 0, dark_frames = 0, dark_posed = 0;
    int first_ok = -1;
    std::vector<double> track_ms;
    for (const slam::FrameRecord& f : recorder.frames()) {
        track_ms.push_back(f.track_ms);
        const bool ok = f.state == slam::TrackingState::ok;
        if (dark[f.index]) {
            ++dark_frames;  // counted apart: a black frame must get no pose
            dark_posed += ok ? 1 : 0;
            continue;
        }
        if (first_ok < 0 && ok && !f.backfilled)
            first_ok = static_cast<int>(f.index);
        if (first_ok >= 0) {
            ++after_init;
            posed_after_init += ok ? 1 : 0;
        }
        posed += ok ? 1 : 0;
    }
    std::sort(track_ms.begin(), track_ms.end());
    // Each change of state with its reason, as `record` prints it: what a failed run needs said.
    slam::TrackingState last = slam::TrackingState::initializing;
    for (const slam::FrameRecord& f : recorder.frames()) {
        if (f.state != last && !dark[f.index])
            std::cerr << s.name << " run " << run << ": frame " << f.index << " " << slam::to_string(f.state)
                      << (f.note.empty() ? "" : " (" + f.note + ")") << "\n";
        last = f.state;
    }
    // Parts that never met have coordinates of their own: each is aligned to the truth by itself,
    // and the error is over all of their frames.
    const slam::SegmentReport& seg = recorder.segments();
    std::set<int> parts;
    for (const slam::FrameRecord& f : recorder.frames()) {
        if (f.state == slam::TrackingState::ok)
            parts.insert(f.segment);
    }
    io::Trajectory estimate;
    std::vector<double> errors;
    for (int part : parts) {
        io::Trajectory piece;
        for (const auto& [stamp, pose] : recorder.trajectory(parts.size() > 1 ? part : -1))
            piece.push_back({stamp.seconds(), pose});
        if (piece.size() >= 3) {
            const eval::AteResult ate = eval::absolute_trajectory_error(s.truth, piece, {});
            errors.insert(errors.end(), ate.errors.begin(), ate.errors.end());
        }
        if (part == seg.largest || parts.size() == 1)
            estimate = piece;  // the trajectory file: one set of coordinates
    }
    if (!a.traj_dir.empty())
        io::write_tum(a.traj_dir + "/" + s.name + "_run" + std::to_string(run) + "_est.txt", estimate);
    const std::size_t frames = recorder.frames().size() - dark_frames;
    nlohmann::ordered_json j{
        {"type", "run"},  {"sequence", s.name},
        {"run", run},     {"frames", frames},
        {"posed", posed}, {"posed_percent", frames > 0 ? 100.0 * static_cast<double>(posed) / frames : 0.0}};
    j["first_ok"] = first_ok;
    j["first_ok_s"] = first_ok < 0
                          ? nlohmann::ordered_json()
                          : nlohmann::ordered_json(s.images[static_cast<std::size_t>(first_ok)].first - t0);
    j["posed_after_init_percent"] =
        after_init > 0 ? 100.0 * static_cast<double>(posed_after_init) / static_cast<double>(after_init)
                       : 0.0;
    if (a.blackout_s > 0)
        j["blackout"] = {{"from_s", dark_from - t0}, {"frames", dark_frames}, {"posed", dark_posed}};
    j["keyframes"] = recorder.map().keyframe_count();
    j["loops"] = recorder.loops();
    j["segments"] = {{"started", seg.started},     {"merged", seg.merged},
                     {"abandoned", seg.abandoned}, {"unjoined", seg.unjoined},
                     {"dropped", seg.dropped},     {"frames_dropped", seg.frames_dropped}};
    j["length_m"] = s.length_m;
    if (!errors.empty()) {
        const double rmse = eval::summarize(errors).rmse;
        j["ate_m"] = rmse;
        j["ate_percent"] = 100 * rmse / s.length_m;
    } else {
        j["ate_m"] = nullptr;
        j["ate_percent"] = nullptr;
    }
    j["track_median_ms"] = track_ms.empty() ? 0.0 : track_ms[track_ms.size() / 2];
    j["seconds"] = seconds;
    return j;
}

void run(const EvalSequencesArgs& a) {
    if (a.real_time && a.sequential)
        throw Error("--real-time gives frames at the camera's rate to threaded mapping; drop --sequential");
    for (const std::string& folder : a.folders) {
        const Sequence s = load_sequence(folder);
        for (int run = 1; run <= a.runs; ++run) {
            nlohmann::ordered_json j = record_once(s, run, a);
            j["threaded"] = !a.sequential;
            j["real_time"] = a.real_time;
            std::cout << j.dump() << std::endl;
        }
    }
}

}  // namespace

void add_eval_sequences(CLI::App* eval) {
    auto a = std::make_shared<EvalSequencesArgs>();
    CLI::App* cmd = eval->add_subcommand("sequences",
                                         "record each sequence folder (camera.yaml + groundtruth.txt or "
                                         "groundtruth_tum.txt) and report frames "
                                         "posed, initialization and ATE per run (JSON lines on stdout)");
    cmd->add_option("folders", a->folders, "sequence folders (TUM or KITTI layout)")->required();
    cmd->add_option("--runs", a->runs, "records of each sequence (threaded runs differ)")
        ->check(CLI::Range(1, 100));
    cmd->add_flag("--sequential", a->sequential, "mapping in the tracking thread (repeatable)");
    cmd->add_flag("--real-time", a->real_time,
                  "give the frames at the sequence's own rate (threaded), as a camera does; images are "
                  "decoded before the run");
    cmd->add_option("--traj-dir", a->traj_dir, "write each run's trajectory here (TUM)");
    cmd->add_option(
           "--blackout", a->blackout_s,
           "a hand over the lens: this many seconds of black frames (counted apart: frames and posed "
           "leave them out; a posed black frame is a failure)")
        ->check(CLI::Range(0.0, 600.0));
    cmd->add_option("--blackout-at", a->blackout_at, "where the blackout starts, as a share of the sequence")
        ->check(CLI::Range(0.0, 1.0));
    add_recorder_research_options(cmd, a->research);
    cmd->callback([a] { run(*a); });
}

}  // namespace blindnav::cli
