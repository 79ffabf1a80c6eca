sea_add_test_dir(link DEPS ${sea_test_deps_link})
