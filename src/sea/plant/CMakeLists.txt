sea_add_layer(plant DEPS sea::lti Eigen3::Eigen)
