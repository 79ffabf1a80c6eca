sea_add_layer(identify DEPS sea::base sea::lti sea::plant Eigen3::Eigen Ceres::ceres NLopt::nlopt)
# Boost.Math (chi^2 quantiles) is used in residual_tests.cpp only, not in a header: a private, build-only
# dependency, so the installed library and its consumers do not need Boost.
target_link_libraries(sea_identify PRIVATE $<BUILD_INTERFACE:Boost::headers>)
