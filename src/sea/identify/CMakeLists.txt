sea_add_layer(identify DEPS sea::lti Eigen3::Eigen Ceres::ceres NLopt::nlopt)
