// The design side refuses by name what it cannot design for: a model with a pole at the origin (sea-identify
// --integrators) or an unstable one; sea-design turns the error into exit 3 with the model file's name.
#include <gtest/gtest.h>

#include <string>

#include "sea/design/nominal_design.hpp"

namespace sea::design {
namespace {

lti::TransferFunction motor(double a0) {
  lti::TransferFunction g;
  g.num = Eigen::VectorXd::Constant(1, 40.0);
  g.den = Eigen::Vector3d(1.0, 8.0, a0);
  return g;
}

TEST(IntegratorRefusal, NamesThePoleAtTheOriginOfAnIntegratingModel) {
  const auto d = design_nominal(motor(0.0), {{-4.0, 0.0}, {-5.0, 0.0}});
  ASSERT_FALSE(d);
  EXPECT_EQ(d.error().code, ErrorCode::kInvalidModel);
  EXPECT_NE(d.error().message.find("pole 0 (an integrator at s = 0"), std::string::npos) << d.error().message;
  EXPECT_EQ(d.error().message.find('\n'), std::string::npos);
}

TEST(IntegratorRefusal, NamesTheUnstablePoleOfAnUnstableModel) {
  const auto d = design_nominal(motor(-9.0), {{-4.0, 0.0}, {-5.0, 0.0}});
  ASSERT_FALSE(d);
  EXPECT_EQ(d.error().code, ErrorCode::kInvalidModel);
  EXPECT_NE(d.error().message.find("pole 1+0i"), std::string::npos) << d.error().message;  // (s + 9) (s - 1)
  EXPECT_NE(d.error().message.find("not in the open left half plane"), std::string::npos);
}

}  // namespace
}  // namespace sea::design
