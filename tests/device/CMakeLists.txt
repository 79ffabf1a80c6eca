sea_add_test_dir(device DEPS ${sea_test_deps_device})
