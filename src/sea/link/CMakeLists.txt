sea_add_layer(link DEPS sea::device sea::sim Threads::Threads)
