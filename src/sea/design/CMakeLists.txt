sea_add_layer(design DEPS sea::device sea::lti sea::plant Eigen3::Eigen NLopt::nlopt)
