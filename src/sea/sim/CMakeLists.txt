sea_add_layer(sim DEPS sea::device sea::plant)
