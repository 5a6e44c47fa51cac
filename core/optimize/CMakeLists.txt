# Ceres (Debian's libceres-dev) solves the nonlinear least squares: a proven solver with robust
# losses and Schur-complement bundle adjustment, instead of hand-written Gauss-Newton.
find_package(Ceres REQUIRED)
add_library(blindnav_optimize pose_optimizer.cpp bundle_adjuster.cpp)
target_link_libraries(blindnav_optimize PUBLIC blindnav_camera Eigen3::Eigen PRIVATE Ceres::ceres)
