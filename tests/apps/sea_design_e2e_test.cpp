// sea-design as a user runs it: the built tool on a model.json or --num/--den. The paper's model must give the
// paper's gains, a controller.json that read_controller (and so the device's validate) accepts with its
// prediction, and every bad input must give exit code 3 (bad usage 2) with one line on stderr.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "sea/io/controller_json.hpp"
#include "sea/io/model_json.hpp"
#include "support/paper.hpp"
#include "support/process.hpp"

namespace paper = sea::test::paper;

namespace {

namespace fs = std::filesystem;

const std::string kTool = SEA_BINARY_DIR "/apps/sea-design/sea-design";

using ToolRun = sea::test::ProcessResult;

std::string slurp(const fs::path& p) { return sea::test::slurp(p.string()); }

// --tune's "after:" line for a Kalman ESO design: its intensity and D inside the box the search was given.
void expect_tuned_eso_within(const std::string& out, double intensity_lo, double intensity_hi, double d_lo,
                             double d_hi) {
  const size_t after = out.find("after:  intensity ");
  ASSERT_NE(after, std::string::npos) << out;
  const double intensity = std::stod(out.substr(after + 18));
  const double d = std::stod(out.substr(out.find(", D ", after) + 4));
  EXPECT_GE(intensity, intensity_lo);
  EXPECT_LE(intensity, intensity_hi);
  EXPECT_GE(d, d_lo);
  EXPECT_LE(d, d_hi);
}

class SeaDesign : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("sea_design_e2e_" + std::to_string(::getpid()));
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  // The tool with a shell argument string (quoting as a user types it); stdout and stderr kept in dir_.
  ToolRun run(const std::string& args) { return sea::test::run_shell("'" + kTool + "' " + args, dir_.string()); }

  fs::path write_paper_model() {
    sea::io::ModelDocument m;
    m.num = {paper::kB0};
    m.den = {1.0, paper::kA1, paper::kA0};
    m.parameters = {{"b0", paper::kB0, 0.005}, {"a1", paper::kA1, 0.1}, {"a0", paper::kA0, 0.3}};
    m.noise_std = 0.002;
    const fs::path p = dir_ / "model.json";
    EXPECT_TRUE(sea::io::write_model(m, p.string()));
    return p;
  }

  fs::path dir_;
};

TEST_F(SeaDesign, PaperModelGivesThePapersGainsAndAControllerTheDeviceAccepts) {
  const fs::path model = write_paper_model();
  const fs::path out = dir_ / "controller.json";
  const ToolRun r = run(model.string() + " -o " + out.string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("K = [" + paper::kK1Text + ", " + paper::kK2Text + "]"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("ISMC+DOB sign"), std::string::npos);
  EXPECT_NE(r.out.find("-3sigma"), std::string::npos);  // perturbed plants from the model's sigmas
  auto doc = sea::io::read_controller(out.string());
  ASSERT_TRUE(doc) << doc.error().message;
  EXPECT_FLOAT_EQ(doc->params.k[0], paper::kK1f);
  EXPECT_EQ(doc->model_fnv1a64, sea::io::fnv1a64_hex(slurp(model)));
  ASSERT_TRUE(doc->has_prediction);
  EXPECT_EQ(doc->predicted.measurement, "y");
  EXPECT_LT(doc->predicted.metrics.max_abs_e, 1.0);
  EXPECT_NEAR(doc->predicted.full_state_metrics.max_abs_e, 0.55, 0.05);
  EXPECT_NEAR(doc->predicted.mean_d_e_steady, 200.0, 5.0);
}

// Issue 25, item 2: model.json's input_delay_s was ignored (0.03, 0.05 and 1e300 gave the design and prediction
// of no delay, exit 0). Now the report names the delay designed for, the stored prediction has it, and a delay
// the loop cannot take is refused by name with exit 6 (a negative one is the reader's: exit 3).
TEST_F(SeaDesign, DesignsForTheModelsInputDelayOrRefusesItByName) {
  auto model_with_delay = [&](double delay_s) {
    sea::io::ModelDocument m;
    m.num = {paper::kB0};
    m.den = {1.0, paper::kA1, paper::kA0};
    m.noise_std = 0.002;
    m.input_delay_s = delay_s;
    const fs::path p = dir_ / "model_delay.json";
    nlohmann::json j = nlohmann::json::parse(sea::io::to_json_text(m));
    j["input_delay_s"] = delay_s;  // as a hand-edited file may hold it
    std::ofstream(p) << j.dump();
    return p;
  };
  const fs::path none_out = dir_ / "c0.json";
  const fs::path out = dir_ / "c30.json";
  ToolRun r0 = run(model_with_delay(0.0).string() + " -o " + none_out.string());
  ASSERT_EQ(r0.exit_code, 0) << r0.err;
  EXPECT_NE(r0.out.find("Delay:      none"), std::string::npos) << r0.out;
  ToolRun r = run(model_with_delay(0.03).string() + " -o " + out.string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("designed for the model's input delay 0.03 s (30 + 0 samples)"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("with the input delay 0.03 s"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("Input delay 0.03 s: the selected design's predicted max|e1| is "), std::string::npos) << r.out;
  auto d0 = sea::io::read_controller(none_out.string());
  auto d30 = sea::io::read_controller(out.string());
  ASSERT_TRUE(d0 && d30);
  EXPECT_DOUBLE_EQ(d30->predicted.input_delay_s, 0.03);
  EXPECT_DOUBLE_EQ(d30->design.input_delay_s, 0.03);
  EXPECT_GT(d30->predicted.metrics.max_abs_e, 1.05 * d0->predicted.metrics.max_abs_e);
  EXPECT_GT(d30->design.peak_delta_q, d0->design.peak_delta_q);
  for (const double far : {0.3, 1e300}) {
    r = run(model_with_delay(far).string() + " -o " + out.string());
    EXPECT_EQ(r.exit_code, 6) << far << r.out << r.err;
    EXPECT_NE(r.err.find("input_delay_s"), std::string::npos) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  }
  r = run(model_with_delay(-0.01).string() + " -o " + out.string());
  EXPECT_EQ(r.exit_code, 3) << r.err;
  EXPECT_NE(r.err.find("input_delay_s"), std::string::npos) << r.err;
}

// Issue 25, item 13: the stored prediction is the median and band over 10 noise seeds, with e from the measured y.
TEST_F(SeaDesign, StoresThePredictionsMedianAndBandOverTenNoiseSeeds) {
  const fs::path model = write_paper_model();
  const fs::path out = dir_ / "rec.json";
  const ToolRun r = run(model.string() +
                        " --config " SEA_SOURCE_DIR "/configs/design-recommended.json --sim-config " SEA_SOURCE_DIR
                        "/configs/sim.json -o " +
                        out.string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("10 noise seeds 1..10"), std::string::npos) << r.out;
  auto doc = sea::io::read_controller(out.string());
  ASSERT_TRUE(doc) << doc.error().message;
  const auto& p = doc->predicted;
  EXPECT_EQ(doc->version, sea::io::kControllerVersion);
  EXPECT_EQ(p.seeds, 10);
  EXPECT_EQ(p.e_from, "measured y");
  EXPECT_LE(p.low.max_abs_e, p.metrics.max_abs_e);
  EXPECT_LE(p.metrics.max_abs_e, p.high.max_abs_e);
  EXPECT_GT(p.high.max_abs_e - p.low.max_abs_e, 0.01);  // the detector's spread: 0.056..0.084
  EXPECT_LT(p.high.max_abs_e, 0.13);
  EXPECT_LE(p.low.hf_rms_u, p.high.hf_rms_u);
  EXPECT_LE(p.mean_d_e_low, p.mean_d_e_high);
}

TEST_F(SeaDesign, FlagsSelectTheImplicitLawAndAFixedDmax) {
  const fs::path out = dir_ / "c.json";
  const ToolRun r = run(paper::kPlantFlags + " --switching implicit --dmax 250 --q-cutoff-hz auto -o " + out.string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  auto doc = sea::io::read_controller(out.string());
  ASSERT_TRUE(doc) << doc.error().message;
  EXPECT_EQ(doc->params.switching, sea::device::Switching::kImplicit);
  EXPECT_EQ(doc->params.dmax_policy, sea::device::DmaxPolicy::kFixed);
  EXPECT_FLOAT_EQ(doc->params.d_max, 250.0f);
  EXPECT_GT(doc->design.q_cutoff_hz, 5.0);
  EXPECT_GE(doc->design.robust_margin, 0.3);
  // The design's own arguments, for a redesign from another model (sea-run's advice); the plant (--num, --den)
  // and the output are not part of them.
  const std::vector<std::string> args = {"--q-cutoff-hz", "auto", "--switching", "implicit", "--dmax", "250"};
  auto sorted = [](std::vector<std::string> v) {  // option order is CLI11's, not the command line's
    std::vector<std::string> pairs;
    for (std::size_t i = 0; i + 1 < v.size(); i += 2) pairs.push_back(v[i] + " " + v[i + 1]);
    std::sort(pairs.begin(), pairs.end());
    return pairs;
  };
  ASSERT_TRUE(doc->design_args);
  EXPECT_EQ(sorted(*doc->design_args), sorted(args));
}

TEST_F(SeaDesign, BadInputsExitWithThreeAndOneLine) {
  const fs::path out = dir_ / "never.json";
  for (const std::string& args : {std::string("/nonexistent/model.json"),
                                  "--num " + paper::kB0Text + " --den 1," + paper::kA1Text + ",-" + paper::kA0Text,
                                  paper::kPlantFlags + " --poles=-4,3", paper::kPlantFlags + " --q-cutoff-hz 100",
                                  paper::kPlantFlags + " --dmax -1"}) {
    const ToolRun r = run(args + " -o " + out.string());
    EXPECT_EQ(r.exit_code, 3) << args << "\n" << r.err;
    EXPECT_EQ(r.err.find("sea-design: error: "), 0u) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_FALSE(fs::exists(out)) << args;
  }
  std::ofstream(dir_ / "broken.json") << "{\"format\": \"sea-model\", \"version\": 1, \"num\": [1]";
  EXPECT_EQ(run((dir_ / "broken.json").string()).exit_code, 3);
  std::ofstream(dir_ / "cfg.json") << "{\"dob\": {\"q_cutof_hz\": 5}}";
  const ToolRun cfg = run(paper::kPlantFlags + " --config " + (dir_ / "cfg.json").string());
  EXPECT_EQ(cfg.exit_code, 3);
  EXPECT_NE(cfg.err.find("dob.q_cutof_hz"), std::string::npos) << cfg.err;
  // Regression (found by tests/fuzz/design_config_fuzz): a number beyond a double aborted sea-design.
  std::ofstream(dir_ / "huge.json") << "{\"dob\": {\"q_cutoff_hz\": 1e99999}}";
  const ToolRun huge = run(paper::kPlantFlags + " --config " + (dir_ / "huge.json").string());
  EXPECT_EQ(huge.exit_code, 3) << huge.err;
  EXPECT_NE(huge.err.find("not valid JSON"), std::string::npos) << huge.err;
  // Regression (found by tests/fuzz/design_config_fuzz): an unknown key with an escaped newline was printed
  // raw, so the error took two lines.
  std::ofstream(dir_ / "nl.json") << "{\"nom\\nal\": {}}";
  const ToolRun nl = run(paper::kPlantFlags + " --config " + (dir_ / "nl.json").string());
  EXPECT_EQ(nl.exit_code, 3) << nl.err;
  EXPECT_EQ(std::count(nl.err.begin(), nl.err.end(), '\n'), 1) << nl.err;
  EXPECT_NE(nl.err.find("'nom\\nal'"), std::string::npos) << nl.err;
  // The closed loop r -> y (sea-identify --closed-loop-model reference) is not a plant: designing for it would
  // close the loop twice.
  std::ofstream(dir_ / "loop.json")
      << "{\"format\": \"sea-model\", \"version\": 2, \"num\": [49.95], "
         "\"den\": [1, 14, 49.95], \"method\": {\"name\": \"closed-loop(r->y)+srivc+oe\"}}";
  const ToolRun loop = run((dir_ / "loop.json").string() + " -o " + out.string());
  EXPECT_EQ(loop.exit_code, 3) << loop.err;
  EXPECT_NE(loop.err.find("this model is a closed loop (reference -> output), not the plant"), std::string::npos)
      << loop.err;
  EXPECT_EQ(std::count(loop.err.begin(), loop.err.end(), '\n'), 1) << loop.err;
  EXPECT_FALSE(fs::exists(out));
}

TEST_F(SeaDesign, APlantWhoseEsoDoesNotDesignDesignsWithTheDobAndIsAnErrorWithTheEsoSelected) {
  // A zero 1e-10 rad/s from s = 0 (at 0 itself the nominal design refuses the plant): the input disturbance is
  // all but invisible in y and the Kalman ESO is refused.
  const std::string plant = "--num 1,1e-10 --den 1,3,2 --sim-config " SEA_SOURCE_DIR "/configs/sim.json";
  const fs::path out = dir_ / "controller.json";
  const ToolRun dob = run(plant + " -o " + out.string());
  ASSERT_EQ(dob.exit_code, 0) << dob.err;
  EXPECT_NE(dob.out.find("no Kalman ESO rows in the table: the input disturbance is not detectable from y (the "
                         "plant's DC gain is 1e-10 of its scale"),
            std::string::npos)
      << dob.out;
  EXPECT_TRUE(fs::exists(out));
  fs::remove(out);
  const ToolRun eso = run(plant + " --observer kalman-eso --no-dob -o " + out.string());
  EXPECT_EQ(eso.exit_code, 3) << eso.err;
  EXPECT_EQ(eso.err.find("sea-design: error: --num/--den: estimator.kind: kalman-eso does not design for this plant: "
                         "the input disturbance is not detectable from y"),
            0u)
      << eso.err;
  EXPECT_EQ(std::count(eso.err.begin(), eso.err.end(), '\n'), 1) << eso.err;
  EXPECT_FALSE(fs::exists(out));
}

TEST_F(SeaDesign, UsageErrorsExitWithTwo) {
  EXPECT_EQ(run("").exit_code, 2);
  EXPECT_EQ(run("--num 1 --den 1,2,3 --switching bogus").exit_code, 2);
  EXPECT_EQ(run("--num 1 --den 1,2,3 --dmax 1 --dob-ratio 0.1").exit_code, 2);
  const ToolRun v = run("--version");
  EXPECT_EQ(v.exit_code, 0);
  EXPECT_EQ(v.out.rfind("sea-design ", 0), 0u);
}

TEST_F(SeaDesign, ShippedConfigIsTheDefaultDesign) {
  const ToolRun a = run(paper::kPlantFlags + " --config configs/design.json");
  const ToolRun b = run(paper::kPlantFlags);
  ASSERT_EQ(a.exit_code, 0) << a.err;
  EXPECT_EQ(a.out, b.out);
}

TEST_F(SeaDesign, FrontPrintsEveryFamilyPointAndPlotsThemWithThePapersAndTheSelectedDesign) {
  const fs::path model = write_paper_model();
  const fs::path plots = dir_ / "plots";
  const ToolRun r =
      run(model.string() + " --config " SEA_SOURCE_DIR "/configs/design-recommended.json --front --plot-dir " +
          plots.string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const size_t at = r.out.find("\nFront (");
  ASSERT_NE(at, std::string::npos) << r.out;
  const std::string table = r.out.substr(at);
  const auto rows = [&](const std::string& family) {
    size_t n = 0;
    for (size_t p = table.find(family); p != std::string::npos; p = table.find(family, p + 1)) ++n;
    return n;
  };
  EXPECT_EQ(rows("paper ISMC+DOB"), 16u);
  EXPECT_EQ(rows("implicit, D floor 60"), 16u);  // the selected design has no floor: the family's default
  EXPECT_EQ(rows("ESO+jump detector, D 60"), 16u);
  EXPECT_EQ(rows("ESO (linear), D 60"), 16u);
  EXPECT_EQ(table.find("no design"), std::string::npos) << table;
  EXPECT_NE(table.find("** front"), std::string::npos);
  EXPECT_NE(table.find("paper's design"), std::string::npos);
  // The recommended design (the ESO with the jump detector) beats the paper's design by 2.5x on both axes.
  const auto axes = [&](const std::string& label) {
    const size_t row = table.find("\n  " + label);
    EXPECT_NE(row, std::string::npos) << label << "\n" << table;
    std::istringstream in(row == std::string::npos ? "" : table.substr(row + 3 + label.size()));
    double e1 = 0.0, hf = 0.0;
    in >> e1 >> hf;
    return std::pair{e1, hf};
  };
  const auto [paper_e1, paper_hf] = axes("paper's design, Q 5 Hz");
  const auto [sel_e1, sel_hf] = axes("selected design   ");
  EXPECT_GT(sel_e1, 0.0);
  EXPECT_LT(2.5 * sel_e1, paper_e1) << table;
  EXPECT_LT(2.5 * sel_hf, paper_hf) << table;
  const std::string dat = slurp(plots / "front.dat");
  EXPECT_NE(dat.find("# overall front"), std::string::npos);
  EXPECT_NE(dat.find("# paper's design"), std::string::npos);
  EXPECT_TRUE(fs::exists(plots / "front.gp"));
  if (std::system("command -v gnuplot > /dev/null 2>&1") == 0) {
    EXPECT_TRUE(fs::exists(plots / "front.png"));
  }

  // The paper's own design is not on it: the implicit family beats it on both axes.
  const ToolRun p = run(model.string() + " --config " SEA_SOURCE_DIR "/configs/design.json --front");
  ASSERT_EQ(p.exit_code, 0) << p.err;
  EXPECT_NE(p.out.find("selected design: dominated"), std::string::npos) << p.out;
}

TEST_F(SeaDesign, FrontDataKeepsOneBlockPerCurveWhenAFamilyHasNoFeasiblePointAndTheTitleNamesTheScenario) {
  // u_max 230: the paper's family saturates at every Q (no feasible point): its block must still be there, or
  // gnuplot's index numbering shifts and the curves get each other's legends.
  // The paper's config with the implicit law and a floor of 57 (the best DOB design); the ESO families cannot be
  // designed without a noise figure (--num/--den), so their blocks are empty too.
  std::string cfg = slurp(SEA_SOURCE_DIR "/configs/design.json");
  const size_t at = cfg.find("\"u_max\": 800.0");
  ASSERT_NE(at, std::string::npos);
  cfg.replace(at, std::string("\"u_max\": 800.0").size(), "\"u_max\": 230.0");
  const fs::path config = dir_ / "design-u230.json";
  std::ofstream(config) << cfg;
  const fs::path plots = dir_ / "plots";
  const ToolRun r = run(paper::kPlantFlags + " --config " + config.string() +
                        " --switching implicit --dmax-floor 57 --q-cutoff-hz 8.3 --front --plot-dir " + plots.string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string dat = slurp(plots / "front.dat");
  // gnuplot's data sets: separated by two blank lines; a set of comment lines alone is no set at all.
  std::vector<std::string> sets;
  for (size_t from = 0; from < dat.size();) {
    const size_t end = std::min(dat.find("\n\n\n", from), dat.size());
    sets.push_back(dat.substr(from, end - from));
    from = end + 3;
  }
  ASSERT_EQ(sets.size(), 4u + 3u) << dat;  // four families, the overall front, the paper's and the selected design
  bool some_empty = false;
  for (const auto& set : sets) {
    bool data = false;
    std::istringstream lines(set);
    for (std::string line; std::getline(lines, line);) data |= !line.empty() && line[0] != '#';
    EXPECT_TRUE(data) << set;
    some_empty |= set.find("NaN") != std::string::npos;
  }
  EXPECT_TRUE(some_empty) << dat;  // the case this test is about did happen
  EXPECT_EQ(sets[0].rfind("# blocks", 0), 0u);
  EXPECT_NE(sets[0].find("# paper ISMC+DOB"), std::string::npos);
  EXPECT_EQ(sets[5].rfind("# paper's design, Q 5 Hz", 0), 0u) << sets[5];
  EXPECT_EQ(sets[6].rfind("# selected design", 0), 0u) << sets[6];
  // The title is the scenario's: --num/--den has no noise, so it names none.
  const std::string gp = slurp(plots / "front.gp");
  EXPECT_NE(gp.find("paper: d = 200 step at 1 s, 6 s, y measured (estimator)"), std::string::npos) << gp;
  EXPECT_EQ(gp.find("noise"), std::string::npos) << gp;
  EXPECT_NE(gp.find("index 0 u 1:2 w lp pt 7 ps 0.8 t 'paper ISMC+DOB (no feasible point)'"), std::string::npos) << gp;
  EXPECT_NE(gp.find("index 1 u 1:2 w lp pt 7 ps 0.8 t 'implicit, D floor 57'"), std::string::npos) << gp;
}

TEST_F(SeaDesign, ThePredictionCoversPlantsThatAreNotTheModelAndTheMarginsKept) {
  const ToolRun r = run(write_paper_model().string() + " --config " SEA_SOURCE_DIR "/configs/design-recommended.json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  for (const char* plant : {"k +30 %", "k -30 %", "friction 10", "mode 35 Hz z 0.2", "+1 sample delay"}) {
    EXPECT_NE(r.out.find(std::string("\n  ") + plant), std::string::npos) << plant;
  }
  const size_t at = r.out.find(
      "Selected design on every prediction plant: the nominal, the +-k sigma corners and the "
      "plants that are not the model");
  ASSERT_NE(at, std::string::npos) << r.out;
  EXPECT_EQ(r.out.find(" NO ", at), std::string::npos) << r.out.substr(at);  // every plant bounded
}

TEST_F(SeaDesign, TuneImprovesItsCost) {
  const ToolRun r = run(paper::kPlantFlags + " --tune");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const size_t before = r.out.find("before:");
  const size_t after = r.out.find("after:");
  ASSERT_NE(before, std::string::npos) << r.out;
  ASSERT_NE(after, std::string::npos);
  const double cost_before = std::stod(r.out.substr(r.out.find("cost", before) + 5));
  const double cost_after = std::stod(r.out.substr(r.out.find("cost", after) + 5));
  EXPECT_LT(cost_after, cost_before);
}

TEST_F(SeaDesign, TuneOfTheRecommendedEsoDesignPrintsTheTunedIntensityAndD) {
  const fs::path model = write_paper_model();
  const ToolRun r = run(model.string() + " --config " SEA_SOURCE_DIR "/configs/design-recommended.json --tune");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("knobs: ESO disturbance intensity"), std::string::npos) << r.out;
  const size_t before = r.out.find("before: intensity ");
  const size_t after = r.out.find("after:  intensity ");
  ASSERT_NE(before, std::string::npos) << r.out;
  ASSERT_NE(after, std::string::npos) << r.out;
  EXPECT_EQ(std::stod(r.out.substr(before + 18)), 10.0);  // the config's start
  expect_tuned_eso_within(r.out, 0.1, 1e4, 20.0, 250.0);
  const double cost_before = std::stod(r.out.substr(r.out.find("cost", before) + 5));
  const double cost_after = std::stod(r.out.substr(r.out.find("cost", after) + 5));
  EXPECT_LE(cost_after, cost_before);
  EXPECT_LT(cost_after, 1e5);  // feasible: every plant bounded, unsaturated, within 2x the nominal's max|e1|
  EXPECT_NE(r.out.find("Tuned design:"), std::string::npos);
}

TEST_F(SeaDesign, TuneKeepsTheEsoBoxTheConfigNarrows) {
  // Left free (0.1..1e4 u^2/s, D 20..250) the search moves the recommended design on this model above both
  // 10 u^2/s and D 60 (to 35 and 68); a box of 2..10 u^2/s and D 20..60 (the start, 10 and 60, is its corner) must
  // hold it below both.
  std::string cfg = slurp(SEA_SOURCE_DIR "/configs/design-recommended.json");
  for (const auto& [from, to] :
       {std::pair<std::string, std::string>{"\"eso_intensity_min\": 0.1,", "\"eso_intensity_min\": 2,"},
        {"\"eso_intensity_max\": 10000.0,", "\"eso_intensity_max\": 10,"},
        {"\"eso_dmax_max_u\": 250.0", "\"eso_dmax_max_u\": 60"}}) {
    const size_t at = cfg.find(from);
    ASSERT_NE(at, std::string::npos) << from;
    cfg.replace(at, from.size(), to);
  }
  const fs::path config = dir_ / "design-narrow.json";
  std::ofstream(config) << cfg;
  const ToolRun r = run(write_paper_model().string() + " --config " + config.string() + " --tune");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("knobs: ESO disturbance intensity 2..10 u^2/s (log), fixed D 20..60;"), std::string::npos)
      << r.out;
  expect_tuned_eso_within(r.out, 2.0, 10.0, 20.0, 60.0);

  // A box the file gets wrong is a one-line error naming the key, exit 3.
  std::ofstream(dir_ / "bad-box.json") << "{\"tune\": {\"eso_intensity_min\": 100, \"eso_intensity_max\": 10}}";
  const ToolRun bad = run(write_paper_model().string() + " --config " + (dir_ / "bad-box.json").string() + " --tune");
  EXPECT_EQ(bad.exit_code, 3) << bad.err;
  EXPECT_NE(bad.err.find("key 'tune.eso_intensity_max': expected a number above tune.eso_intensity_min = 100, got 10"),
            std::string::npos)
      << bad.err;
  EXPECT_EQ(std::count(bad.err.begin(), bad.err.end(), '\n'), 1) << bad.err;
}

}  // namespace
