#include "core/solve/two_view_initializer.hpp"

#include <algorithm>
#include <cmath>
#include <functional>

#include <opencv2/calib3d.hpp>
#include <opencv2/core/eigen.hpp>

#include "core/solve/triangulation.hpp"

namespace blindnav::solve {
namespace {

constexpr double kChi2Score = 5.991;  // the score's constant (2 dof, 95 %)
constexpr double kChi2Line = 3.841;   // point-to-epipolar-line test (1 dof, 95 %)

double homography_score(const cv::Mat& h, const std::vector<cv::Point2f>& p1,
                        const std::vector<cv::Point2f>& p2) {
    if (h.empty())
        return 0;
    Eigen::Matrix3d h12;
    cv::cv2eigen(h, h12);
    const Eigen::Matrix3d h21 = h12.inverse();
    double score = 0;
    for (std::size_t i = 0; i < p1.size(); ++i) {
        const Eigen::Vector3d a(p1[i].x, p1[i].y, 1), b(p2[i].x, p2[i].y, 1);
        const Eigen::Vector3d ab = h12 * a, ba = h21 * b;
        const double e2 = (ab.hnormalized() - b.head<2>()).squaredNorm();
        const double e1 = (ba.hnormalized() - a.head<2>()).squaredNorm();
        if (e1 < kChi2Score && e2 < kChi2Score)
            score += (kChi2Score - e1) + (kChi2Score - e2);
    }
    return score;
}

double fundamental_score(const cv::Mat& f, const std::vector<cv::Point2f>& p1,
                         const std::vector<cv::Point2f>& p2) {
    if (f.empty())
        return 0;
    Eigen::Matrix3d f21;
    cv::cv2eigen(f, f21);
    double score = 0;
    for (std::size_t i = 0; i < p1.size(); ++i) {
        const Eigen::Vector3d a(p1[i].x, p1[i].y, 1), b(p2[i].x, p2[i].y, 1);
        const Eigen::Vector3d l2 = f21 * a, l1 = f21.transpose() * b;
        const double d2 = std::pow(l2.dot(b), 2) / (l2.head<2>().squaredNorm() + 1e-18);
        const double d1 = std::pow(l1.dot(a), 2) / (l1.head<2>().squaredNorm() + 1e-18);
        if (d1 < kChi2Line && d2 < kChi2Line)
            score += (kChi2Score - d1) + (kChi2Score - d2);
    }
    return score;
}

struct Candidate {
    Eigen::Isometry3d t21 = Eigen::Isometry3d::Identity();
    std::vector<std::pair<int, int>> pairs;
    std::vector<Eigen::Vector3d> points;
    double parallax_deg = 0;
};

// Triangulates the pairs for one relative pose; keeps what passes the checks.
Candidate triangulate_all(const camera::PinholeCamera& cam, const Eigen::Matrix3d& r,
                          const Eigen::Vector3d& t, const std::vector<std::pair<int, int>>& pairs,
                          const feature::Features& f1, const feature::Features& f2) {
    Candidate c;
    c.t21.linear() = r;
    c.t21.translation() = t.normalized();
    TriangulationCheck check;
    check.min_parallax_cos = 1.0;  // parallax is judged over all points below
    check.sigma2_1 = check.sigma2_2 = 4.0;
    std::vector<double> parallaxes;
    for (const auto& [i, j] : pairs) {
        const auto x = triangulate_checked(cam, Eigen::Isometry3d::Identity(), c.t21,
                                           f1.undistorted[static_cast<std::size_t>(i)],
                                           f2.undistorted[static_cast<std::size_t>(j)], check);
        if (!x)
            continue;
        const Eigen::Vector3d ray1 = x->normalized();
        const Eigen::Vector3d ray2 =
            (*x - (-(c.t21.linear().transpose() * c.t21.translation()))).normalized();
        parallaxes.push_back(std::acos(std::clamp(ray1.dot(ray2), -1.0, 1.0)) * 180.0 / CV_PI);
        c.pairs.emplace_back(i, j);
        c.points.push_back(*x);
    }
    if (!parallaxes.empty()) {
        // ORB-SLAM's measure: the 50th largest parallax. Far points never have much; what matters
        // is that enough near points do (and a rotation gives none at all).
        std::sort(parallaxes.begin(), parallaxes.end(), std::greater<>());
        c.parallax_deg = parallaxes[std::min<std::size_t>(50, parallaxes.size() - 1)];
    }
    return c;
}

Eigen::Vector3d bearing(const camera::PinholeCamera& cam, const Eigen::Vector2d& px) {
    return Eigen::Vector3d((px.x() - cam.cx()) / cam.fx(), (px.y() - cam.cy()) / cam.fy(), 1).normalized();
}

}  // namespace

double rotation_residual_px(const camera::PinholeCamera& cam, const std::vector<Eigen::Vector2d>& x1,
                            const std::vector<Eigen::Vector2d>& x2) {
    return fit_rotation(cam, x1, x2).median_residual_px;
}

RotationFit fit_rotation(const camera::PinholeCamera& cam, const std::vector<Eigen::Vector2d>& x1,
                         const std::vector<Eigen::Vector2d>& x2) {
    if (x1.size() < 3)
        return {};
    std::vector<Eigen::Vector3d> b1, b2;
    for (std::size_t k = 0; k < x1.size(); ++k) {
        b1.push_back(bearing(cam, x1[k]));
        b2.push_back(bearing(cam, x2[k]));
    }
    // The rotation that best maps the bearings of image 1 onto those of image 2 (Kabsch), fitted
    // again on the better half of the matches twice: the fundamental matrix's inliers include
    // matches no rotation explains, which pulled a least-squares fit off a pure turn on the spot
    // (0.7-0.9 px, then past the 1.8 px bar as the turn grew, and a map was made from it).
    std::vector<std::size_t> fit(b1.size());
    for (std::size_t k = 0; k < fit.size(); ++k)
        fit[k] = k;
    Eigen::Matrix3d r = Eigen::Matrix3d::Identity();
    std::vector<double> residuals(b1.size());
    for (int round = 0; round < 3; ++round) {
        Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
        for (std::size_t k : fit)
            cov += b2[k] * b1[k].transpose();
        const Eigen::JacobiSVD<Eigen::Matrix3d> svd(cov, Eigen::ComputeFullU | Eigen::ComputeFullV);
        Eigen::Matrix3d d = Eigen::Matrix3d::Identity();
        d(2, 2) = (svd.matrixU() * svd.matrixV().transpose()).determinant() < 0 ? -1 : 1;
        r = svd.matrixU() * d * svd.matrixV().transpose();
        for (std::size_t k = 0; k < b1.size(); ++k)
            residuals[k] = std::acos(std::clamp((r * b1[k]).dot(b2[k]), -1.0, 1.0));
        std::vector<std::size_t> order(b1.size());
        for (std::size_t k = 0; k < order.size(); ++k)
            order[k] = k;
        std::sort(order.begin(), order.end(),
                  [&](std::size_t a, std::size_t b) { return residuals[a] < residuals[b]; });
        fit.assign(order.begin(),
                   order.begin() + static_cast<long>(std::max<std::size_t>(3, order.size() / 2)));
    }
    std::nth_element(residuals.begin(), residuals.begin() + static_cast<long>(residuals.size() / 2),
                     residuals.end());
    return {r, residuals[residuals.size() / 2] * 0.5 * (cam.fx() + cam.fy())};
}

std::optional<TwoViewResult> initialize_two_view(const camera::PinholeCamera& cam,
                                                 const feature::Features& f1, const feature::Features& f2,
                                                 const std::vector<int>& matches12,
                                                 const TwoViewOptions& options, std::string* reason) {
    auto fail = [&](const std::string& why) -> std::optional<TwoViewResult> {
        if (reason != nullptr)
            *reason = why;
        return std::nullopt;
    };
    std::vector<cv::Point2f> p1, p2;
    std::vector<std::pair<int, int>> all;
    for (std::size_t i = 0; i < matches12.size(); ++i) {
        if (matches12[i] < 0)
            continue;
        const auto j = static_cast<std::size_t>(matches12[i]);
        p1.emplace_back(static_cast<float>(f1.undistorted[i].x()), static_cast<float>(f1.undistorted[i].y()));
        p2.emplace_back(static_cast<float>(f2.undistorted[j].x()), static_cast<float>(f2.undistorted[j].y()));
        all.emplace_back(static_cast<int>(i), matches12[i]);
    }
    if (static_cast<int>(all.size()) < options.min_matches) {
        return fail("only " + std::to_string(all.size()) + " matches");
    }
    cv::Mat mask_h, mask_f;
    const cv::Mat h = cv::findHomography(p1, p2, cv::RANSAC, 2.0, mask_h, 2000, 0.999);
    const cv::Mat f = cv::findFundamentalMat(p1, p2, cv::FM_RANSAC, 1.0, 0.999, mask_f);
    const double sh = homography_score(h, p1, p2);
    const double sf = fundamental_score(f.rows == 3 ? f : cv::Mat(), p1, p2);
    if (sh + sf <= 0)
        return fail("no model fits");
    auto inliers_of = [&](const cv::Mat& mask) {
        std::vector<std::pair<int, int>> out;
        for (std::size_t k = 0; k < all.size() && !mask.empty(); ++k) {
            if (mask.at<uchar>(static_cast<int>(k)))
                out.push_back(all[k]);
        }
        return out;
    };
    const std::vector<std::pair<int, int>> inliers_h = inliers_of(mask_h);
    const std::vector<std::pair<int, int>> inliers_f =
        f.rows == 3 ? inliers_of(mask_f) : decltype(inliers_h){};
    // The matches either model explains: the poses are judged on them all (a homography's pose
    // triangulates the points off its plane too).
    std::vector<std::pair<int, int>> inliers;
    for (std::size_t k = 0; k < all.size(); ++k) {
        if ((!mask_h.empty() && mask_h.at<uchar>(static_cast<int>(k))) ||
            (f.rows == 3 && !mask_f.empty() && mask_f.at<uchar>(static_cast<int>(k))))
            inliers.push_back(all[k]);
    }
    // How far the matches are from a pure rotation, whatever pose the models give: a homography
    // of a camera that has barely moved decomposes into a confident but made-up translation (on a
    // foreign walk: 4 cm forward decomposed as a step up, with 1.1 deg median "parallax").
    std::vector<Eigen::Vector2d> x1, x2;
    for (const auto& [i, j] : inliers) {
        x1.push_back(f1.undistorted[static_cast<std::size_t>(i)]);
        x2.push_back(f2.undistorted[static_cast<std::size_t>(j)]);
    }
    const RotationFit turn = fit_rotation(cam, x1, x2);
    const double turned_deg = Eigen::AngleAxisd(turn.rotation).angle() * 180.0 / CV_PI;
    const double min_off_rotation_deg = std::max(options.min_rotation_residual_deg,
                                                 options.min_skew_residual_share * options.readout_skew_deg);
    const double min_off_rotation_px = min_off_rotation_deg * CV_PI / 180.0 * 0.5 * (cam.fx() + cam.fy());
    if (turn.median_residual_px < min_off_rotation_px) {
        return fail("not enough parallax (the view has only turned, " + std::to_string(turned_deg) +
                    " deg: " + std::to_string(turn.median_residual_px) + " px off a pure rotation, " +
                    std::to_string(min_off_rotation_px) + " needed): move, do not only turn");
    }

    // The model that explains the matches better by ORB-SLAM's scores (symmetric transfer errors
    // with a robust cut): a plane seen head on scores both alike, where the fundamental matrix is
    // degenerate (at a threshold of 0.5 a wall gave a pose 87 deg off), so the homography wins
    // from 0.45. Counting the points each pose triangulates does not tell them apart: a
    // homography's pose for a general scene triangulates nearly as many. A walk's first
    // centimetres forward can choose the homography too, whose decomposition then makes up a
    // step upwards: the pure-rotation test above refuses those. Another pose of the chosen
    // model that explains nearly as many points makes the choice a guess, so wait for more motion.
    const bool use_h = sh / (sh + sf) > 0.45 || f.rows != 3;
    const std::string model = use_h ? "homography" : "fundamental";

    cv::Mat k_cv;
    cv::eigen2cv(cam.K(), k_cv);
    std::vector<Candidate> candidates;
    auto add = [&](const Eigen::Matrix3d& r, const Eigen::Vector3d& t) {
        if (t.norm() >= 1e-9)  // else a pure rotation
            candidates.push_back(triangulate_all(cam, r, t, inliers, f1, f2));
    };
    if (use_h && !h.empty()) {
        std::vector<cv::Mat> rs, ts, ns;
        cv::decomposeHomographyMat(h, k_cv, rs, ts, ns);
        for (std::size_t s = 0; s < rs.size(); ++s) {
            Eigen::Matrix3d r;
            Eigen::Vector3d t;
            cv::cv2eigen(rs[s], r);
            cv::cv2eigen(ts[s], t);
            add(r, t);
        }
    }
    if (!use_h && inliers_f.size() >= 8) {
        std::vector<cv::Point2f> q1, q2;
        for (const auto& [i, j] : inliers_f) {
            q1.emplace_back(static_cast<float>(f1.undistorted[static_cast<std::size_t>(i)].x()),
                            static_cast<float>(f1.undistorted[static_cast<std::size_t>(i)].y()));
            q2.emplace_back(static_cast<float>(f2.undistorted[static_cast<std::size_t>(j)].x()),
                            static_cast<float>(f2.undistorted[static_cast<std::size_t>(j)].y()));
        }
        // The pose comes from the calibrated five-point essential matrix on the fundamental
        // matrix's inliers, which is far better conditioned than K^T F K (measured: 9.5 deg
        // translation direction error from K^T F K at 0.5 px noise).
        const cv::Mat e = cv::findEssentialMat(q1, q2, k_cv, cv::RANSAC, 0.999, 1.0);
        if (e.rows == 3 && e.cols == 3) {
            cv::Mat r_cv, t_cv;
            cv::recoverPose(e, q1, q2, k_cv, r_cv, t_cv);
            Eigen::Matrix3d r;
            Eigen::Vector3d t;
            cv::cv2eigen(r_cv, r);
            cv::cv2eigen(t_cv, t);
            add(r, t);
        }
    }
    if (candidates.empty())
        return fail("no pose from the " + model + (use_h ? "" : " matrix"));
    std::sort(candidates.begin(), candidates.end(),
              [](const Candidate& a, const Candidate& b) { return a.points.size() > b.points.size(); });
    const Candidate& best = candidates.front();
    if (candidates.size() > 1 && candidates[1].points.size() > 0.75 * best.points.size())
        return fail("ambiguous " + model + " decomposition (" + std::to_string(best.points.size()) + " and " +
                    std::to_string(candidates[1].points.size()) + " points)");
    if (static_cast<int>(best.points.size()) < options.min_triangulated) {
        return fail("only " + std::to_string(best.points.size()) + " points triangulated");
    }
    if (best.points.size() < 0.7 * (use_h ? inliers_h.size() : inliers_f.size()))
        return fail("too few inliers triangulate");
    if (best.parallax_deg < options.min_parallax_deg) {
        return fail("not enough parallax (" + std::to_string(best.parallax_deg) + " deg, " +
                    (use_h ? "homography" : "fundamental") + ", " + std::to_string(best.points.size()) + "/" +
                    std::to_string(inliers.size()) + " inliers triangulated): move, do not only turn");
    }
    TwoViewResult r;
    r.camera2_from_camera1 = best.t21;
    r.pairs = best.pairs;
    r.points = best.points;
    r.model = use_h ? "homography" : "fundamental";
    r.parallax_deg = best.parallax_deg;
    return r;
}

}  // namespace blindnav::solve
