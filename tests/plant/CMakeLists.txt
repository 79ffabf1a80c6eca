sea_add_test_dir(plant DEPS ${sea_test_deps_plant})
