sea_add_layer(link DEPS sea::device sea::plant sea::sim)
