sea_add_layer(design DEPS sea::lti sea::plant sea::device NLopt::nlopt)
