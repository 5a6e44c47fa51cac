#include "core/eval/top_view_plot.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include <Eigen/Eigenvalues>
#include <opencv2/imgproc.hpp>

#include "core/common/error.hpp"
#include "core/geometry/point_spread.hpp"
#include "core/io/image_file.hpp"

namespace blindnav::eval {

void plot_top_view(const std::vector<PlotSeries>& series, const std::string& title,
                   const std::string& png_path) {
    if (series.empty() || series.front().positions.size() < 2) {
        throw Error(png_path + ": nothing to plot");
    }
    // Principal axes of the first series.
    const auto& ref = series.front().positions;
    const geometry::PointSpread spread = geometry::point_spread(ref);
    const Eigen::Vector3d& mean = spread.mean;
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(spread.scatter);
    const Eigen::Vector3d ax = eig.eigenvectors().col(2), ay = eig.eigenvectors().col(1);

    double min_u = 1e300, max_u = -1e300, min_v = 1e300, max_v = -1e300;
    for (const auto& s : series) {
        for (const auto& p : s.positions) {
            const double u = (p - mean).dot(ax), v = (p - mean).dot(ay);
            min_u = std::min(min_u, u), max_u = std::max(max_u, u);
            min_v = std::min(min_v, v), max_v = std::max(max_v, v);
        }
    }
    constexpr int kSize = 800, kMargin = 60;
    const double span = std::max({max_u - min_u, max_v - min_v, 1e-9});
    const double scale = (kSize - 2 * kMargin) / span;
    auto to_px = [&](const Eigen::Vector3d& p) {
        const double u = (p - mean).dot(ax), v = (p - mean).dot(ay);
        return cv::Point(static_cast<int>(kMargin + (u - min_u) * scale),
                         static_cast<int>(kSize - kMargin - (v - min_v) * scale));
    };

    cv::Mat img(kSize, kSize, CV_8UC3, cv::Scalar(255, 255, 255));
    int legend_y = 50;
    for (const auto& s : series) {
        std::vector<cv::Point> pts;
        for (const auto& p : s.positions)
            pts.push_back(to_px(p));
        const cv::Scalar colour(s.b, s.g, s.r);
        cv::polylines(img, pts, false, colour, 2, cv::LINE_AA);
        if (!pts.empty())
            cv::circle(img, pts.front(), 6, colour, 2, cv::LINE_AA);
        cv::line(img, {kSize - 220, legend_y}, {kSize - 180, legend_y}, colour, 3);
        cv::putText(img, s.label, {kSize - 170, legend_y + 5}, cv::FONT_HERSHEY_SIMPLEX, 0.55, colour, 1,
                    cv::LINE_AA);
        legend_y += 25;
    }
    // Scale bar: a round length near a fifth of the plot.
    const double target = span / 5;
    const double unit = std::pow(10.0, std::floor(std::log10(target)));
    const double bar = unit * (target / unit >= 5 ? 5 : target / unit >= 2 ? 2 : 1);
    const int bar_px = static_cast<int>(bar * scale);
    cv::line(img, {kMargin, kSize - 25}, {kMargin + bar_px, kSize - 25}, cv::Scalar(0, 0, 0), 2);
    char text[64];
    std::snprintf(text, sizeof text, "%g m", bar);
    cv::putText(img, text, {kMargin + bar_px + 8, kSize - 20}, cv::FONT_HERSHEY_SIMPLEX, 0.5,
                cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
    cv::putText(img, title, {kMargin, 30}, cv::FONT_HERSHEY_SIMPLEX, 0.6, cv::Scalar(0, 0, 0), 1,
                cv::LINE_AA);
    try {
        io::write_image(png_path, img);
    } catch (const Error& e) {
        throw Error(std::string("cannot write the plot: ") + e.what());
    }
}

}  // namespace blindnav::eval
