sea_add_test_dir(identify DEPS ${sea_test_deps_identify})
