# Ceres (cmake/Ceres.cmake) solves bundle adjustment. The six-parameter pose-only problem is
# solved by hand (see pose_optimizer.cpp): there the setup of a Ceres problem cost more than the solve.
add_library(blindnav_optimize pose_optimizer.cpp se3_params.cpp bundle_adjuster.cpp pose_graph.cpp
            reprojection_cost.cpp)
target_link_libraries(blindnav_optimize PUBLIC blindnav_camera Eigen3::Eigen PRIVATE Ceres::ceres)
