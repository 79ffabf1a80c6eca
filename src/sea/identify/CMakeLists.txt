sea_add_layer(identify DEPS sea::lti Ceres::ceres NLopt::nlopt)
