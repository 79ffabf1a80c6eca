// apps/common: the gnuplot runner (no shell: any path plots; gnuplot's own error line comes back; a missing
// gnuplot is named), the printf-to-string helper, the UTC time stamp, the tools' flag parse with CLI11's
// version flag, and sea-design's flags (CLI11 parses the pole lists and numbers).
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "common/exit_codes.hpp"
#include "common/gnuplot.hpp"
#include "common/tool.hpp"
#include "sea-chirp/flags.hpp"
#include "sea-design/flags.hpp"
#include "sea-identify/flags.hpp"
#include "sea/base/format.hpp"
#include "support/paper.hpp"

namespace paper = sea::test::paper;

namespace {

namespace fs = std::filesystem;

class Gnuplot : public ::testing::Test {
 protected:
  void SetUp() override {
    // A quote, a space, a dollar and a semicolon: each would break (or run) a command built for a shell.
    dir_ = fs::temp_directory_path() / ("sea apps_common " + std::to_string(::getpid())) / "it's $(x); a";
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_.parent_path()); }
  fs::path write(const std::string& name, const std::string& text) {
    std::ofstream(dir_ / name) << text;
    return dir_ / name;
  }
  fs::path dir_;
};

TEST_F(Gnuplot, PlotsIntoADirectoryWhoseNameAShellWouldMisread) {
  if (!sea::apps::gnuplot_available()) GTEST_SKIP() << "gnuplot is not installed";
  // Run in the directory, names relative to it (as the tools' plot directories do).
  const fs::path script = write("a.gp", "set terminal png size 200,100\nset output 'a.png'\nplot sin(x)\n");
  auto r = sea::apps::run_gnuplot(script, dir_);
  ASSERT_TRUE(r) << r.error();
  EXPECT_TRUE(fs::exists(dir_ / "a.png"));
  // From elsewhere, with the full path as a quoted gnuplot string.
  const fs::path png = dir_ / "b's.png";
  const fs::path script2 = write("b.gp", "set terminal png size 200,100\nset output " +
                                             sea::apps::gnuplot_quote(png.string()) + "\nplot cos(x)\n");
  auto r2 = sea::apps::run_gnuplot(script2);
  ASSERT_TRUE(r2) << r2.error();
  EXPECT_TRUE(fs::exists(png));
}

TEST_F(Gnuplot, ABadScriptGivesGnuplotsOwnErrorLine) {
  if (!sea::apps::gnuplot_available()) GTEST_SKIP() << "gnuplot is not installed";
  const fs::path script = write("bad.gp", "set terminal png\nset output 'c.png'\nset frobnicate\n");
  auto r = sea::apps::run_gnuplot(script, dir_);
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().rfind("gnuplot failed on " + script.string() + ": ", 0), 0u) << r.error();
  EXPECT_NE(r.error().find("line 3: unrecognized option"), std::string::npos) << r.error();
  EXPECT_EQ(r.error().find('\n'), std::string::npos) << r.error();
}

TEST_F(Gnuplot, AMissingGnuplotIsNamedNotMistakenForAFailedScript) {
  const std::string path = std::getenv("PATH") != nullptr ? std::getenv("PATH") : "";
  ::setenv("PATH", dir_.c_str(), 1);  // nothing called gnuplot in there
  const bool available = sea::apps::gnuplot_available();
  auto r = sea::apps::run_gnuplot(write("x.gp", "print 1\n"), dir_);
  ::setenv("PATH", path.c_str(), 1);
  EXPECT_FALSE(available);
  ASSERT_FALSE(r);
  EXPECT_NE(r.error().find("gnuplot is not installed"), std::string::npos) << r.error();
}

TEST(GnuplotQuote, DoublesTheQuoteInsideASingleQuotedString) {
  EXPECT_EQ(sea::apps::gnuplot_quote("plain"), "'plain'");
  EXPECT_EQ(sea::apps::gnuplot_quote("it's"), "'it''s'");
  EXPECT_EQ(sea::apps::gnuplot_quote("a \"b\" $c"), "'a \"b\" $c'");
}

TEST(GnuplotQuote, WritesAControlCharacterAsAnEscapeInADoubleQuotedString) {
  // A newline inside '...' would end gnuplot's command (a unit "N\nm" in chirp.json broke the plot script).
  EXPECT_EQ(sea::apps::gnuplot_quote("N\nm"), "\"N\\012m\"");
  EXPECT_EQ(sea::apps::gnuplot_quote("a\t\"b\\'"), "\"a\\011\\\"b\\\\'\"");
}

TEST_F(Gnuplot, EveryQuotedStringReadsBackAsItsText) {
  if (!sea::apps::gnuplot_available()) GTEST_SKIP() << "gnuplot is not installed";
  const std::vector<std::string> texts = {
      "plain", "it's", "a \"b\" $c @d", "N\nm", "two\r\nlines\\ and a tab\t.", std::string("\x01\x1f") + "'\"\\"};
  std::string script = "set print " + sea::apps::gnuplot_quote((dir_ / "printed.txt").string()) + "\n";
  std::string expected;
  for (const std::string& t : texts) {
    script += "print " + sea::apps::gnuplot_quote(t) + "\n";
    expected += t + "\n";
  }
  auto r = sea::apps::run_gnuplot(write("print.gp", script), dir_);
  ASSERT_TRUE(r) << r.error();
  std::ifstream in(dir_ / "printed.txt", std::ios::binary);
  std::ostringstream printed;
  printed << in.rdbuf();
  EXPECT_EQ(printed.str(), expected);
}

TEST(Strf, FormatsLikePrintfWithoutALengthLimit) {
  EXPECT_EQ(sea::strf("0x%08x", 0xbeefu), "0x0000beef");
  EXPECT_EQ(sea::strf("%.4g Hz", 1.23456), "1.235 Hz");
  EXPECT_EQ(sea::strf("%s", std::string(1000, 'x').c_str()).size(), 1000u);
  EXPECT_EQ(sea::strf("%s", ""), "");
}

TEST(ShellWord, QuotesOnlyWhatAShellWouldMisread) {
  EXPECT_EQ(sea::apps::shell_word("configs/design-recommended.json"), "configs/design-recommended.json");
  EXPECT_EQ(sea::apps::shell_word("-4,-5"), "-4,-5");
  EXPECT_EQ(sea::apps::shell_word("my run.csv"), "'my run.csv'");
  EXPECT_EQ(sea::apps::shell_word("it's"), "'it'\\''s'");
  EXPECT_EQ(sea::apps::shell_word("$HOME;rm"), "'$HOME;rm'");
  EXPECT_EQ(sea::apps::shell_word(""), "''");
}

TEST(UtcTimestamp, IsIso8601InUtc) {
  EXPECT_TRUE(std::regex_match(sea::apps::utc_timestamp(), std::regex(R"(\d{4}-\d\d-\d\dT\d\d:\d\d:\d\dZ)")));
}

// Runs Tool::parse on argv (argv[0] = the tool's name).
int parse(CLI::App& app, std::vector<std::string> args) {
  args.insert(args.begin(), "sea-test");
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  testing::internal::CaptureStdout();
  testing::internal::CaptureStderr();
  const auto code = sea::apps::Tool("sea-test").parse(app, static_cast<int>(argv.size()), argv.data());
  testing::internal::GetCapturedStdout();
  testing::internal::GetCapturedStderr();
  return code ? *code : -1;
}

TEST(Tool, GuardTurnsAnEscapedExceptionIntoOneErrorLineAndExitOne) {
  const sea::apps::Tool tool("sea-test");
  EXPECT_EQ(tool.guard([] { return sea::apps::kExitNoResult; }), sea::apps::kExitNoResult);  // passes codes on
  testing::internal::CaptureStderr();
  const int code = tool.guard([]() -> int { throw std::runtime_error("boom"); });
  const std::string err = testing::internal::GetCapturedStderr();
  EXPECT_EQ(code, sea::apps::kExitInternal);
  EXPECT_EQ(err, "sea-test: error: internal error: boom\n");
  testing::internal::CaptureStderr();
  EXPECT_EQ(tool.guard([]() -> int { throw 7; }), sea::apps::kExitInternal);
  EXPECT_EQ(testing::internal::GetCapturedStderr(), "sea-test: error: internal error: an unknown exception\n");
}

TEST(Tool, VersionHelpAndBadFlagsGiveTheDocumentedExitCodes) {
  CLI::App app;
  sea::apps::Tool("sea-test").add_version_flag(app);
  int n = 0;
  app.add_option("--n", n);
  EXPECT_EQ(parse(app, {"--n", "3"}), -1);  // go on
  EXPECT_EQ(n, 3);
  EXPECT_EQ(parse(app, {"--version"}), sea::apps::kExitOk);
  EXPECT_EQ(parse(app, {"--help"}), sea::apps::kExitOk);
  EXPECT_EQ(parse(app, {"--bogus"}), sea::apps::kExitUsage);
  EXPECT_EQ(parse(app, {"--n", "x"}), sea::apps::kExitUsage);
}

sea::design_app::DesignFlags design_flags(const std::vector<std::string>& args, int* code) {
  CLI::App app;
  sea::design_app::DesignFlags f;
  sea::design_app::add_design_flags(app, f);
  *code = parse(app, args);
  return f;
}

TEST(DesignFlags, PoleListsAreRealOrComplexPerItem) {
  int code = 0;
  auto f = design_flags({"--poles=-4,-5", "--observer-poles=-3+2i,-3-2i"}, &code);
  ASSERT_EQ(code, -1);
  ASSERT_EQ(f.poles.size(), 2u);  // two real poles, not the complex number -4-5i
  EXPECT_EQ(f.poles[0], std::complex<double>(-4.0, 0.0));
  EXPECT_EQ(f.poles[1], std::complex<double>(-5.0, 0.0));
  ASSERT_EQ(f.observer_poles.size(), 2u);
  EXPECT_EQ(f.observer_poles[0], std::complex<double>(-3.0, 2.0));
  EXPECT_EQ(f.observer_poles[1], std::complex<double>(-3.0, -2.0));
  design_flags({"--poles=-4,x"}, &code);
  EXPECT_EQ(code, sea::apps::kExitUsage);
}

TEST(DesignFlags, AListFlagTakesOneArgumentSoTheModelAfterItStaysTheModel) {
  int code = 0;
  auto f = design_flags({"--poles", "-4,-5", "model.json", "--observer-poles", "-40,-50"}, &code);
  ASSERT_EQ(code, -1);
  EXPECT_EQ(f.model_path, "model.json");
  EXPECT_EQ(f.poles.size(), 2u);
  EXPECT_EQ(f.observer_poles.size(), 2u);
  f = design_flags({"--den", "1,2,3", "m.json"}, &code);
  ASSERT_EQ(code, -1);
  EXPECT_EQ(f.model_path, "m.json");
  EXPECT_EQ(f.den.size(), 3u);
}

TEST(DesignFlags, NumberListsAndTheQCutoffAreChecked) {
  int code = 0;
  auto f = design_flags({"--num", paper::kB0Text, "--den", paper::kDenList, "--q-cutoff-hz", "auto"}, &code);
  ASSERT_EQ(code, -1);
  EXPECT_EQ(f.num, std::vector<double>({paper::kB0}));
  EXPECT_EQ(f.den, std::vector<double>({1.0, paper::kA1, paper::kA0}));
  sea::design::DesignOptions o;
  o.q_auto = false;
  ASSERT_TRUE(sea::design_app::apply_flags(f, o));
  EXPECT_TRUE(o.q_auto);
  for (const std::vector<std::string>& bad :
       {std::vector<std::string>{"--den", "1,a"}, {"--num", "inf"}, {"--q-cutoff-hz", "fast"}}) {
    design_flags(bad, &code);
    EXPECT_EQ(code, sea::apps::kExitUsage) << bad[0] << " " << bad[1];
  }
  f = design_flags({"--q-cutoff-hz", "7.5", "--dmax", "1", "--dob-ratio", "0.1"}, &code);
  ASSERT_EQ(code, -1);
  auto r = sea::design_app::apply_flags(f, o);
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().code, sea::apps::kExitUsage);
  f.dob_ratio.reset();
  ASSERT_TRUE(sea::design_app::apply_flags(f, o));
  EXPECT_FALSE(o.q_auto);
  EXPECT_EQ(o.q_cutoff_hz, 7.5);
  EXPECT_EQ(o.dmax_policy, sea::device::DmaxPolicy::kFixed);
}

}  // namespace

namespace {

sea::identify_app::IdentifyFlags identify_flags(const std::vector<std::string>& args, int* code) {
  CLI::App app;
  sea::identify_app::IdentifyFlags f;
  sea::identify_app::add_identify_flags(app, f);
  *code = parse(app, args);
  return f;
}

TEST(IdentifyFlags, OrdersAreAPairParsedByCli11AndTheDelayAutoOrSamples) {
  int code = 0;
  auto f = identify_flags({"log.csv", "--orders", "1:4", "--delay", "3", "--offset", "mean"}, &code);
  ASSERT_EQ(code, -1);
  auto o = sea::identify_app::options_from(f);
  ASSERT_TRUE(o) << o.error().message;
  ASSERT_TRUE(o->orders);
  EXPECT_EQ(o->orders->min_poles, 1);
  EXPECT_EQ(o->orders->max_poles, 4);
  EXPECT_EQ(o->fit.delay_samples, 3);
  EXPECT_EQ(o->preprocess.offset, sea::identify::OffsetRemoval::kMean);
  for (const std::vector<std::string>& bad : {std::vector<std::string>{"--orders", "4"},
                                              {"--orders", "1:x"},
                                              {"--orders", "1:2:3"},
                                              {"--offset", "median"}}) {
    identify_flags(bad, &code);
    EXPECT_EQ(code, sea::apps::kExitUsage) << bad[0] << " " << bad[1];
  }
  // The pair takes one argument: the log after it is not read as the pair's second number.
  f = identify_flags({"--orders", "2", "log.csv"}, &code);
  EXPECT_EQ(code, sea::apps::kExitUsage);
  f = identify_flags({"--orders", "1:3", "log.csv"}, &code);
  ASSERT_EQ(code, -1);
  EXPECT_EQ(f.log_path, "log.csv");
  f = identify_flags({"log.csv", "--delay", "soon"}, &code);
  ASSERT_EQ(code, -1);
  o = sea::identify_app::options_from(f);
  ASSERT_FALSE(o);
  EXPECT_EQ(o.error().code, sea::apps::kExitUsage);
  EXPECT_EQ(o.error().message, "--delay: expected 'auto' or samples >= 0, got 'soon'");
}

TEST(IdentifyFlags, NoLogIsUsageAndAnOutputInAMissingDirectoryIsRefusedBeforeTheFit) {
  int code = 0;
  auto f = identify_flags({}, &code);
  ASSERT_EQ(code, -1);
  auto o = sea::identify_app::options_from(f);
  ASSERT_FALSE(o);
  EXPECT_EQ(o.error().code, sea::apps::kExitUsage);
  f = identify_flags({"log.csv", "-o", "/nonexistent/dir/model.json"}, &code);
  o = sea::identify_app::options_from(f);
  ASSERT_FALSE(o);
  EXPECT_EQ(o.error().code, sea::apps::kExitBadInput);
  EXPECT_NE(o.error().message.find("'/nonexistent/dir' does not exist"), std::string::npos) << o.error().message;
}

}  // namespace

namespace {

sea::chirp_app::ChirpFlags chirp_flags(const std::vector<std::string>& args, int* code) {
  CLI::App app;
  sea::chirp_app::ChirpFlags f;
  sea::chirp_app::add_chirp_flags(app, f);
  *code = parse(app, args);
  return f;
}

// The tests run from the source root: configs/chirp.json is the default config (1 kHz, 921600 baud).
TEST(ChirpFlags, ASlowSerialLinkIsDecimatedAutomaticallyUnlessDecimateIsGiven) {
  const std::string out = (fs::temp_directory_path() / ("sea_chirp_flags_" + std::to_string(::getpid()))).string();
  int code = 0;
  auto f = chirp_flags({"--port", "/dev/ttyUSB9", "--baud", "115200", "-o", out}, &code);
  ASSERT_EQ(code, -1);
  testing::internal::CaptureStderr();
  auto plan = sea::chirp_app::plan_from(f);
  const std::string err = testing::internal::GetCapturedStderr();
  ASSERT_TRUE(plan) << plan.error().message;
  EXPECT_EQ(plan->cfg.chirp.decimate, 3);  // 1000 Hz * 230 bits * 1.05 = 241500 bit/s over 115200
  EXPECT_EQ(plan->decimate_auto, "3 (1000 Hz of chirp frames does not fit 115200 baud)");
  EXPECT_NE(err.find("logging 1 sample in 3"), std::string::npos) << err;
  EXPECT_EQ(plan->planned, sea::device::chirp_sample_count(plan->cfg.chirp));

  f = chirp_flags({"--port", "/dev/ttyUSB9", "--baud", "115200", "--decimate", "1", "-o", out}, &code);
  plan = sea::chirp_app::plan_from(f);
  ASSERT_TRUE(plan);
  EXPECT_EQ(plan->cfg.chirp.decimate, 1);
  EXPECT_TRUE(plan->decimate_auto.empty());
  f = chirp_flags({"--port", "sim", "--baud", "115200", "-o", out}, &code);  // in-process: no serial link
  plan = sea::chirp_app::plan_from(f);
  ASSERT_TRUE(plan);
  EXPECT_EQ(plan->cfg.chirp.decimate, 1);
}

TEST(ChirpFlags, ABadChirpIsBadInputAndAMissingOutputIsUsage) {
  int code = 0;
  auto f = chirp_flags({"--duration-s", "1", "--fade-s", "1", "-o", "x.csv"}, &code);
  ASSERT_EQ(code, -1);
  auto plan = sea::chirp_app::plan_from(f);
  ASSERT_FALSE(plan);
  EXPECT_EQ(plan.error().code, sea::apps::kExitBadInput);
  EXPECT_EQ(plan.error().message, "invalid chirp: fade_s 1 must be between 0 and duration_s / 2 (nothing was sent)");
  f = chirp_flags({}, &code);
  plan = sea::chirp_app::plan_from(f);
  ASSERT_FALSE(plan);
  EXPECT_EQ(plan.error().code, sea::apps::kExitUsage);
  EXPECT_EQ(plan.error().message, "no output file: give -o LOG.csv");
}

}  // namespace
