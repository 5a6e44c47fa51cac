#include <iostream>
#include <memory>
#include <string>

#include <nlohmann/json.hpp>

#include "core/eval/top_view_plot.hpp"
#include "core/eval/trajectory_error.hpp"
#include "core/io/trajectory_io.hpp"
#include "tools/cli/commands.hpp"

namespace blindnav::cli {
namespace {

struct EvalArgs {
    std::string gt, est, gt_format = "auto", est_format = "auto", gt_times, est_times, align = "sim3", plot;
    double max_dt = 0.02;
    double delta = 1;
    std::string delta_unit = "f";
};

void add_common(CLI::App* cmd, EvalArgs& a) {
    cmd->add_option("--gt", a.gt, "ground-truth trajectory (TUM, KITTI or EuRoC CSV)")->required();
    cmd->add_option("--est", a.est, "estimated trajectory")->required();
    cmd->add_option("--gt-format", a.gt_format, "auto|tum|kitti|euroc");
    cmd->add_option("--est-format", a.est_format, "auto|tum|kitti|euroc");
    cmd->add_option("--gt-times", a.gt_times, "times file of a KITTI ground truth");
    cmd->add_option("--est-times", a.est_times, "times file of a KITTI estimate");
    cmd->add_option("--align", a.align, "sim3 (monocular default), se3 or none");
    cmd->add_option("--max-dt", a.max_dt, "association window in seconds");
    cmd->add_option("--plot", a.plot, "draw both trajectories from above to this PNG");
}

nlohmann::ordered_json stats_json(const eval::ErrorStats& s) {
    return {{"rmse", s.rmse}, {"mean", s.mean}, {"median", s.median}, {"max", s.max}};
}

void plot(const EvalArgs& a, const io::Trajectory& gt, const io::Trajectory& est,
          const eval::AteResult& ate) {
    eval::PlotSeries g{"ground truth", {}, 40, 40, 40};
    eval::PlotSeries e{"estimate (aligned)", {}, 30, 30, 220};
    for (const auto& pair : ate.pairs) {
        g.positions.push_back(gt[pair.gt].camera_to_world.translation());
        e.positions.push_back(
            ate.alignment.apply(Eigen::Vector3d(est[pair.est].camera_to_world.translation())));
    }
    char title[160];
    std::snprintf(title, sizeof title, "ATE rmse %.3f m, %zu poses, align %s", ate.stats.rmse,
                  ate.pairs.size(), a.align.c_str());
    eval::plot_top_view({g, e}, title, a.plot);
}

void run_ate(const EvalArgs& a) {
    const io::Trajectory gt = io::read_trajectory(a.gt, io::parse_trajectory_format(a.gt_format), a.gt_times);
    const io::Trajectory est =
        io::read_trajectory(a.est, io::parse_trajectory_format(a.est_format), a.est_times);
    const eval::AteResult r =
        eval::absolute_trajectory_error(gt, est, {eval::parse_align_mode(a.align.c_str()), a.max_dt});
    nlohmann::ordered_json j = stats_json(r.stats);
    j["scale"] = r.alignment.scale;
    j["matched"] = r.pairs.size();
    j["gt"] = gt.size();
    j["est"] = est.size();
    if (!a.plot.empty()) {
        plot(a, gt, est, r);
    }
    std::cout << j.dump() << std::endl;
}

void run_rpe(const EvalArgs& a) {
    const io::Trajectory gt = io::read_trajectory(a.gt, io::parse_trajectory_format(a.gt_format), a.gt_times);
    const io::Trajectory est =
        io::read_trajectory(a.est, io::parse_trajectory_format(a.est_format), a.est_times);
    eval::RpeOptions o;
    o.align = eval::parse_align_mode(a.align.c_str());
    o.max_dt = a.max_dt;
    o.delta = a.delta;
    o.unit = a.delta_unit == "m" ? eval::DeltaUnit::metres : eval::DeltaUnit::frames;
    const eval::RpeResult r = eval::relative_pose_error(gt, est, o);
    nlohmann::ordered_json j = stats_json(r.translation);
    j["rot_deg"] = stats_json(r.rotation_deg);
    j["delta"] = a.delta;
    j["delta_unit"] = a.delta_unit;
    j["pairs"] = r.translation.count;
    j["scale"] = r.alignment.scale;
    j["matched"] = r.matched;
    j["gt"] = gt.size();
    j["est"] = est.size();
    if (!a.plot.empty()) {
        plot(a, gt, est, eval::absolute_trajectory_error(gt, est, {o.align, o.max_dt}));
    }
    std::cout << j.dump() << std::endl;
}

}  // namespace

void add_eval_command(CLI::App& app) {
    CLI::App* eval = app.add_subcommand("eval", "trajectory evaluation against ground truth");
    eval->require_subcommand(1);
    auto args = std::make_shared<EvalArgs>();
    CLI::App* ate = eval->add_subcommand("ate", "absolute trajectory error after alignment (JSON on stdout)");
    add_common(ate, *args);
    ate->callback([args] { run_ate(*args); });
    auto rargs = std::make_shared<EvalArgs>();
    CLI::App* rpe = eval->add_subcommand("rpe", "relative pose error (JSON on stdout)");
    add_common(rpe, *rargs);
    rpe->add_option("--delta", rargs->delta, "pair distance (frames or metres)");
    rpe->add_option("--delta-unit", rargs->delta_unit, "f (frames) or m (metres)")
        ->check(CLI::IsMember({"f", "m"}));
    rpe->callback([rargs] { run_rpe(*rargs); });
    add_eval_routes(eval);
    add_eval_sequences(eval);
}

}  // namespace blindnav::cli
