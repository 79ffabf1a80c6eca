sea_add_layer(link DEPS sea::device sea::lti sea::plant sea::sim)
