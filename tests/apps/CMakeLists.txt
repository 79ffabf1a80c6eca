sea_add_test_dir(apps DEPS ${sea_test_deps_apps})
