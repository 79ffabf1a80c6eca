sea_add_layer(lti DEPS Eigen3::Eigen)
