sea_add_test_dir(design DEPS ${sea_test_deps_design})
