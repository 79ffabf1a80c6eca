// sea-design on a model.json with Coulomb friction, as a user runs it with the recommended config and the virtual
// SEA's sensor: the report names the share of F_c the feed-forward applies and what it weighed, and controller.json
// carries that share of the model's levels (design::choose_friction_share).
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <string>

#include "sea/io/controller_json.hpp"
#include "sea/io/model_json.hpp"
#include "support/paper.hpp"
#include "support/process.hpp"

namespace paper = sea::test::paper;

namespace {

namespace fs = std::filesystem;

const std::string kTool = SEA_BINARY_DIR "/apps/sea-design/sea-design";

class SeaDesignFriction : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("sea_design_friction_e2e_" + std::to_string(::getpid()));
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  sea::test::ProcessResult run(const std::string& args) {
    return sea::test::run_shell("'" + kTool + "' " + args, dir_.string());
  }
  fs::path dir_;
};

TEST_F(SeaDesignFriction, TheRecommendedDesignCompensatesTheShareOfFcItsPredictionChose) {
  sea::io::ModelDocument m;
  m.num = {paper::kB0};
  m.den = {1.0, paper::kA1, paper::kA0};
  m.noise_std = 0.002;
  sea::io::ModelFriction f;
  f.law = sea::plant::FrictionLaw::coulomb(15.0);
  m.friction = f;
  const fs::path model = dir_ / "model.json";
  ASSERT_TRUE(sea::io::write_model(m, model.string()));
  const fs::path out = dir_ / "controller.json";
  const auto r = run("'" + model.string() + "' --config '" SEA_SOURCE_DIR "/configs/design-recommended.json' -o '" +
                     out.string() + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const size_t at = r.out.find("            share ");
  ASSERT_NE(at, std::string::npos) << r.out;
  const double share = std::stod(r.out.substr(at + 18));
  EXPECT_GT(share, 0.0);
  EXPECT_LT(share, 1.0);  // the whole F_c over-pushes at stops and reversals (tests/design/friction_comp_test.cpp)
  EXPECT_NE(r.out.find(" F_c sign(v)"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("(full F_c: "), std::string::npos) << r.out;
  auto doc = sea::io::read_controller(out.string());
  ASSERT_TRUE(doc) << doc.error().message;
  EXPECT_NEAR(static_cast<double>(doc->params.coulomb_positive), share * 15.0, 1e-4);
  EXPECT_NEAR(static_cast<double>(doc->params.coulomb_negative), share * 15.0, 1e-4);
  EXPECT_GT(doc->params.friction_band, 0.0f);
}

}  // namespace
