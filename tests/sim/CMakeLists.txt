sea_add_test_dir(sim DEPS ${sea_test_deps_sim})
