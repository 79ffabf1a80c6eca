sea_add_test_dir(lti DEPS ${sea_test_deps_lti})
