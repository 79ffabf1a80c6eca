sea_add_layer(plant DEPS sea::lti)
