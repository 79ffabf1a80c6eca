sea_add_test_dir(io DEPS ${sea_test_deps_io})
