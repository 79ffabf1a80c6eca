// JsonReader, the reader every io document uses: where an error is (the dotted path), what was expected
// (types and ranges), unknown keys, the first error kept, and one-line messages for any document.
#include "sea/io/json_reader.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <complex>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace sea::io {
namespace {

// The error of reading `text` with `body`, or "" when it read cleanly.
template <class F>
std::string error_of(const std::string& text, F&& body, const char* noun = "key") {
  JsonReader r(text, "t.json", noun);
  JsonNode root = r.root();
  body(root);
  const auto s = r.status();
  return s ? std::string() : s.error().message;
}

bool one_line(const std::string& s) { return s.find('\n') == std::string::npos && s.find('\r') == std::string::npos; }

TEST(JsonReader, NamesTheDottedPathWithArrayIndices) {
  const std::string text = R"({"a": {"b": [1, {"c": "x"}]}})";
  EXPECT_EQ(error_of(text,
                     [](JsonNode& root) {
                       double d = 0;
                       root["a"]["b"][1]["c"].read(&d);
                     }),
            "t.json: key 'a.b[1].c': expected a number, got \"x\"");
  EXPECT_EQ(error_of(
                text,
                [](JsonNode& root) {
                  double d = 0;
                  root["a"]["b"][1]["c"].read(&d);
                },
                "field"),
            "t.json: field 'a.b[1].c': expected a number, got \"x\"");
}

TEST(JsonReader, ReadsEachTypeAndLeavesAbsentKeysAtTheirDefault) {
  JsonReader r(R"({"d": -2.5, "f": 3, "i": 7, "b": true, "s": "hi", "z": [1, 2], "v": [1, 2, 3], "m": [[1], [2, 3]],
                   "k": "sat", "a": [4, 5]})",
               "t.json");
  JsonNode root = r.root();
  double d = 0;
  float f = 0;
  int i = 0;
  bool b = false;
  std::string s;
  std::complex<double> z;
  std::vector<double> v;
  std::vector<std::vector<double>> m;
  enum class K { kSign, kSat } k = K::kSign;
  std::array<float, 2> a{};
  double untouched = 42.0;
  EXPECT_TRUE(root["d"].read(&d));
  EXPECT_TRUE(root["f"].read(&f));
  EXPECT_TRUE(root["i"].read(&i));
  EXPECT_TRUE(root["b"].read(&b));
  EXPECT_TRUE(root["s"].read(&s));
  EXPECT_TRUE(root["z"].read(&z));
  EXPECT_TRUE(root["v"].read(&v));
  EXPECT_TRUE(root["m"].read(&m));
  EXPECT_TRUE(root["k"].read(&k, {{"sign", K::kSign}, {"sat", K::kSat}}));
  EXPECT_TRUE(root["a"].read(&a));
  EXPECT_FALSE(root["absent"].read(&untouched));
  root.done();
  ASSERT_TRUE(r.status()) << r.status().error().message;
  EXPECT_EQ(d, -2.5);
  EXPECT_EQ(f, 3.0f);
  EXPECT_EQ(i, 7);
  EXPECT_TRUE(b);
  EXPECT_EQ(s, "hi");
  EXPECT_EQ(z, std::complex<double>(1, 2));
  EXPECT_EQ(v, (std::vector<double>{1, 2, 3}));
  EXPECT_EQ(m, (std::vector<std::vector<double>>{{1}, {2, 3}}));
  EXPECT_EQ(k, K::kSat);
  EXPECT_EQ(a, (std::array<float, 2>{4, 5}));
  EXPECT_EQ(untouched, 42.0);
}

TEST(JsonReader, RangesAreInclusiveOrStrictAsAskedAndShownInTheMessage) {
  auto read = [](const std::string& value, Range range) {
    return error_of("{\"x\": " + value + "}", [&](JsonNode& root) {
      double d = 0;
      root["x"].read(&d, range);
    });
  };
  EXPECT_EQ(read("0", Range::at_least(0)), "");
  EXPECT_EQ(read("-0.1", Range::at_least(0)), "t.json: key 'x': expected a number >= 0, got -0.1");
  EXPECT_EQ(read("0", Range::above(0)), "t.json: key 'x': expected a number > 0, got 0");
  EXPECT_EQ(read("1e-06", Range::at_least(1e-6)), "");
  EXPECT_EQ(read("0.99", Range::between(0, 0.99)), "");
  EXPECT_EQ(read("1", Range::between(0, 0.99)), "t.json: key 'x': expected a number in [0, 0.99], got 1");
  EXPECT_EQ(read("3601", Range::between(0.01, 3600)), "t.json: key 'x': expected a number in [0.01, 3600], got 3601");
}

TEST(JsonReader, IntegersAreWholeNumbersInRangeWhateverTheirJsonForm) {
  auto read = [](const std::string& value, IntRange range) {
    std::int64_t out = -1;
    const std::string e = error_of("{\"n\": " + value + "}", [&](JsonNode& root) { root["n"].read(&out, range); });
    return e.empty() ? std::to_string(out) : e;
  };
  EXPECT_EQ(read("2", {0, 4}), "2");
  EXPECT_EQ(read("2.0", {0, 4}), "2");
  EXPECT_EQ(read("4e0", {0, 4}), "4");
  EXPECT_EQ(read("2.5", {0, 4}), "t.json: key 'n': expected an integer 0..4, got 2.5");
  EXPECT_EQ(read("5", {0, 4}), "t.json: key 'n': expected an integer 0..4, got 5");
  EXPECT_EQ(read("-1", {0, 4}), "t.json: key 'n': expected an integer 0..4, got -1");
  EXPECT_EQ(read("\"2\"", {0, 4}), "t.json: key 'n': expected an integer 0..4, got \"2\"");
  EXPECT_EQ(read("true", {0, 4}), "t.json: key 'n': expected an integer 0..4, got true");
}

// Overflow: a value past the target type, or past 64 bits (which JSON allows), is an error, never a wrap.
TEST(JsonReader, RefusesIntegersThatOverflowTheTarget) {
  auto read_u8 = [](const std::string& value) {
    return error_of("{\"n\": " + value + "}", [](JsonNode& root) {
      std::uint8_t out = 0;
      root["n"].read(&out);
    });
  };
  EXPECT_EQ(read_u8("255"), "");
  EXPECT_EQ(read_u8("256"), "t.json: key 'n': expected an integer 0..255, got 256");
  auto read_i64 = [](const std::string& value, std::int64_t* out) {
    return error_of("{\"n\": " + value + "}", [&](JsonNode& root) { root["n"].read(out); });
  };
  std::int64_t v = 0;
  EXPECT_EQ(read_i64("-9223372036854775808", &v), "");
  EXPECT_EQ(v, INT64_MIN);
  EXPECT_EQ(read_i64("9223372036854775807", &v), "");
  EXPECT_EQ(v, INT64_MAX);
  EXPECT_EQ(read_i64("9223372036854775808", &v), "t.json: key 'n': expected an integer, got 9223372036854775808");
  EXPECT_EQ(read_i64("18446744073709551615", &v), "t.json: key 'n': expected an integer, got 18446744073709551615");
  EXPECT_EQ(read_i64("1e300", &v), "t.json: key 'n': expected an integer, got 1e+300");
  EXPECT_EQ(read_i64("99999999999999999999999", &v), "t.json: key 'n': expected an integer, got 9.999999999999999e+22");
  // A uint32_t field in a narrower range keeps the range's bounds.
  const std::string e = error_of(R"({"n": 4294967296})", [](JsonNode& root) {
    std::uint32_t out = 0;
    root["n"].read(&out, IntRange{1, 4294967295LL});
  });
  EXPECT_EQ(e, "t.json: key 'n': expected an integer 1..4294967295, got 4294967296");
}

TEST(JsonReader, AFloatFieldRefusesANumberBeyondFloat) {
  EXPECT_EQ(error_of(R"({"x": -1e39})",
                     [](JsonNode& root) {
                       float f = 0;
                       root["x"].read(&f);
                     }),
            "t.json: key 'x': expected a number that fits a float (|x| <= 3.4e+38), got -1e+39");
}

// JSON text has no NaN or infinity (1e99999 is a parse error), but a document built in code can.
TEST(JsonReader, RefusesNonFiniteNumbersOfADocumentBuiltInCode) {
  nlohmann::json doc = {{"x", std::nan("")}, {"y", 1.0}};
  JsonReader r(&doc, "built");
  JsonNode root = r.root();
  double x = 5.0;
  EXPECT_FALSE(root["x"].read(&x));
  EXPECT_EQ(x, 5.0);
  ASSERT_FALSE(r.status());
  EXPECT_EQ(r.status().error().message.rfind("built: key 'x': expected a finite number", 0), 0u)
      << r.status().error().message;
}

TEST(JsonReader, WrongTypesSayWhatWasExpected) {
  auto err = [](const std::string& text, auto body) { return error_of(text, body); };
  EXPECT_EQ(err(R"({"b": 1})",
                [](JsonNode& root) {
                  bool b = false;
                  root["b"].read(&b);
                }),
            "t.json: key 'b': expected true or false, got 1");
  EXPECT_EQ(err(R"({"s": null})",
                [](JsonNode& root) {
                  std::string s;
                  root["s"].read(&s);
                }),
            "t.json: key 's': expected a string, got null");
  EXPECT_EQ(err(R"({"o": [1, 2]})",
                [](JsonNode& root) {
                  double d = 0;
                  root["o"]["x"].read(&d);
                }),
            "t.json: key 'o': expected an object {...}, got [1, 2]");
  EXPECT_EQ(err(R"({"v": {"a": 1}})",
                [](JsonNode& root) {
                  std::vector<double> v;
                  root["v"].read(&v);
                }),
            "t.json: key 'v': expected an array of numbers, got {\"a\": 1}");
  EXPECT_EQ(err(R"({"v": [1, "2"]})",
                [](JsonNode& root) {
                  std::vector<double> v;
                  root["v"].read(&v);
                }),
            "t.json: key 'v[1]': expected a number, got \"2\"");
  EXPECT_EQ(err(R"({"a": [1, 2, 3]})",
                [](JsonNode& root) {
                  std::array<float, 2> a{};
                  root["a"].read(&a);
                }),
            "t.json: key 'a': expected an array of 2 numbers, got [1, 2, 3]");
  EXPECT_EQ(err(R"({"z": [1]})",
                [](JsonNode& root) {
                  std::complex<double> z;
                  root["z"].read(&z);
                }),
            "t.json: key 'z': expected a number or [re, im], got [1]");
  enum class K { kA, kB, kC } k = K::kA;
  EXPECT_EQ(err(R"({"k": "d"})",
                [&](JsonNode& root) {
                  root["k"].read(&k, {{"a", K::kA}, {"b", K::kB}, {"c", K::kC}});
                }),
            "t.json: key 'k': expected \"a\", \"b\" or \"c\", got \"d\"");
  EXPECT_EQ(err(R"({"format": "sea-model"})", [](JsonNode& root) { root["format"].expect("sea-sim"); }),
            "t.json: key 'format': expected \"sea-sim\", got \"sea-model\"");
  EXPECT_EQ(err(R"({"version": 2})", [](JsonNode& root) { root["version"].expect_version(1); }),
            "t.json: key 'version': this tool reads version 1, got 2");
}

TEST(JsonReader, RequiredKeysAreMissingOnlyWhereTheirParentIsPresent) {
  EXPECT_EQ(error_of(R"({"p": {}})",
                     [](JsonNode& root) {
                       double d = 0;
                       root["p"]["value"].required().read(&d);
                     }),
            "t.json: key 'p.value': missing (expected a number)");
  EXPECT_EQ(error_of(R"({})",
                     [](JsonNode& root) {
                       std::vector<double> v;
                       root["num"].required().read(&v);
                     }),
            "t.json: key 'num': missing (expected an array of numbers)");
  // An absent optional object: its required keys are not asked for.
  EXPECT_EQ(error_of(R"({})",
                     [](JsonNode& root) {
                       double d = 0;
                       root["p"]["value"].required().read(&d);
                     }),
            "");
  EXPECT_EQ(error_of(R"({})", [](JsonNode& root) { root["p"].required().done(); }),
            "t.json: key 'p': missing (expected an object {...})");
}

TEST(JsonReader, UnknownKeysAreErrorsListingTheKnownOnesAndUnderscoreKeysAreDocumentation) {
  const auto body = [](JsonNode& root) {
    JsonNode s = root["sensor"];
    double d = 0;
    s["noise_std_y"].read(&d);
    s.has("adc_bits");  // asked for: known, though absent
    s.done();
    root.done();
  };
  EXPECT_EQ(error_of(R"({"_about": "x", "sensor": {"_doc": {}, "noise_std_y": 1}})", body), "");
  EXPECT_EQ(error_of(R"({"sensor": {"noise_sdt_y": 1}})", body),
            "t.json: key 'sensor.noise_sdt_y': unknown key (expected one of: noise_std_y, adc_bits)");
  EXPECT_EQ(error_of(R"({"plant": {}})", body), "t.json: key 'plant': unknown key (expected one of: sensor)");
}

// Found by the fuzzers before this reader existed: a key with an escaped newline was printed raw.
TEST(JsonReader, MessagesStayOneLineForKeysAndValuesWithControlCharacters) {
  const auto body = [](JsonNode& root) {
    double d = 0;
    root["x"].read(&d);
    root.done();
  };
  const std::string nl = error_of(R"({"x": 1, "nom\nal\r\u0001": 2})", body);
  EXPECT_TRUE(one_line(nl)) << nl;
  EXPECT_NE(nl.find("'nom\\nal\\r\\u0001'"), std::string::npos) << nl;
  const std::string value = error_of(R"({"x": "two\nlines"})", body);
  EXPECT_TRUE(one_line(value)) << value;
  EXPECT_NE(value.find("got \"two\\nlines\""), std::string::npos) << value;
}

TEST(JsonReader, ShortensLongValuesInMessages) {
  std::string numbers = "1";
  for (int i = 0; i < 2000; ++i) numbers += ", 1";
  const std::string text = "{\"x\": \"" + std::string(5000, 'a') + "\", \"y\": [" + numbers + "]}";
  for (const char* key : {"x", "y"}) {
    const std::string e = error_of(text, [&](JsonNode& root) {
      bool b = false;
      root[key].read(&b);
    });
    EXPECT_LT(e.size(), 120u) << e;
    EXPECT_NE(e.find("..."), std::string::npos) << e;
  }
  const std::string many = error_of(R"({"v": [[1, [2, [3, [4]]]], 5, 6, 7]})", [](JsonNode& root) {
    std::string s;
    root["v"].read(&s);
  });
  EXPECT_EQ(many, "t.json: key 'v': expected a string, got [[1, [...]], 5, 6, 7]");
}

// nlohmann parses 100000 nested arrays, but its dump() (and copy) recurse once per level: an error
// message that dumped the value would overflow the stack instead of reporting.
TEST(JsonReader, ReportsAVeryDeeplyNestedValueWithoutRecursingIntoIt) {
  constexpr int kDepth = 100000;
  const std::string deep = std::string(kDepth, '[') + std::string(kDepth, ']');
  const std::string e = error_of("{\"x\": " + deep + "}", [](JsonNode& root) {
    double d = 0;
    root["x"].read(&d);
  });
  EXPECT_EQ(e, "t.json: key 'x': expected a number, got [[[...]]]");
  JsonReader top(deep, "deep.json");
  top.root();
  ASSERT_FALSE(top.status());
  EXPECT_EQ(top.status().error().message, "deep.json: expected a JSON object {...} at the top level");
  const std::string in_list = error_of("{\"v\": [1, " + deep + "]}", [](JsonNode& root) {
    std::vector<std::vector<double>> v;
    root["v"].read(&v);
  });
  EXPECT_EQ(in_list, "t.json: key 'v[0]': expected an array of numbers, got 1");
}

TEST(JsonReader, ReportsTextThatIsNotJsonWithLineColumnAndReason) {
  JsonReader r("{\n  \"a\": 1,\n  }", "c.json");
  r.root();
  ASSERT_FALSE(r.status());
  EXPECT_EQ(r.status().error().code, ErrorCode::kParse);
  EXPECT_EQ(r.status().error().message.rfind("c.json: not valid JSON at line 3, column 3: syntax error", 0), 0u)
      << r.status().error().message;
  JsonReader big("{\"a\": 1e99999}", "c.json");
  ASSERT_FALSE(big.status());
  EXPECT_EQ(big.status().error().code, ErrorCode::kParse);
  EXPECT_NE(big.status().error().message.find("number overflow"), std::string::npos) << big.status().error().message;
  for (const std::string& bad :
       {std::string(""), std::string("\"\x01\""), std::string("{\"a\": \"\\uD800\"}"), std::string("[1, 2,]"),
        std::string("{\"a\": 1} x"), "[" + std::string(5000, '1') + "]", "[\"" + std::string(5000, 'x')}) {
    JsonReader b(bad, "c.json");
    ASSERT_FALSE(b.status()) << bad;
    EXPECT_TRUE(one_line(b.status().error().message)) << b.status().error().message;
    EXPECT_LT(b.status().error().message.size(), 200u) << b.status().error().message;
  }
}

TEST(JsonReader, KeepsTheFirstErrorAndReadsNothingAfterIt) {
  JsonReader r(R"({"a": "x", "b": 2})", "t.json");
  JsonNode root = r.root();
  double a = 0;
  double b = 0;
  EXPECT_FALSE(root["a"].read(&a));
  EXPECT_FALSE(root["b"].read(&b));
  EXPECT_EQ(b, 0.0);
  root["b"].fail("later");
  r.fail("whole document");
  root.done();
  ASSERT_FALSE(r.status());
  EXPECT_EQ(r.status().error().message, "t.json: key 'a': expected a number, got \"x\"");
  EXPECT_FALSE(r.result(1));
}

TEST(JsonReader, CustomErrorsUseTheSameFormat) {
  JsonReader r(R"({"m": {}})", "t.json");
  JsonNode root = r.root();
  root["m"]["den"].fail("missing (num is given)");
  EXPECT_EQ(r.status().error().message, "t.json: key 'm.den': missing (num is given)");
  EXPECT_EQ(field_error("m.json", "field", "den[0]", "must be 1").message, "m.json: field 'den[0]': must be 1");
  JsonReader whole("{}", "t.json");
  whole.fail("the plant is unstable");
  EXPECT_EQ(whole.status().error().message, "t.json: the plant is unstable");
  EXPECT_EQ(whole.status().error().code, ErrorCode::kInvalid);
}

TEST(JsonReader, WalksArraysOfObjects) {
  JsonReader r(R"({"ps": [{"name": "b0", "value": 1}, {"name": "a1"}]})", "m.json", "field");
  JsonNode root = r.root();
  JsonNode ps = root["ps"];
  ASSERT_EQ(ps.size("parameters"), 2u);
  std::vector<std::string> names;
  for (std::size_t i = 0; i < ps.size() && r.ok(); ++i) {
    JsonNode p = ps[i];
    double v = 0;
    p["name"].read(&names.emplace_back());
    p["value"].required().read(&v);
  }
  ASSERT_FALSE(r.status());
  EXPECT_EQ(r.status().error().message, "m.json: field 'ps[1].value': missing (expected a number)");
  EXPECT_EQ(names, (std::vector<std::string>{"b0", "a1"}));
  JsonReader not_array(R"({"ps": 3})", "m.json", "field");
  EXPECT_EQ(not_array.root()["ps"].size("parameters"), 0u);
  EXPECT_EQ(not_array.status().error().message, "m.json: field 'ps': expected an array of parameters, got 3");
}

}  // namespace
}  // namespace sea::io

namespace sea::io {
namespace {

// Issue 25, item 10: a key given twice is refused with its path and the line of the second one, wherever it
// is; the last value never wins silently.
TEST(JsonReader, RefusesAKeyThatAppearsTwiceNamingItsPathAndLine) {
  const auto error = [](const std::string& text) {
    JsonReader r(text, "t.json");
    const auto s = r.status();
    return s ? std::string() : s.error().message;
  };
  EXPECT_EQ(error("{\"a\": 1,\n \"a\": 2}"),
            "t.json: key 'a' appears twice (again at line 2, column 2; a key may be "
            "given once)");
  EXPECT_EQ(error("{\"chirp\": {\"f0_hz\": 1,\n\n \"f1_hz\": 2, \"f0_hz\": 3}}"),
            "t.json: key 'chirp.f0_hz' appears twice (again at line 3, column 14; a key may be given once)");
  EXPECT_EQ(error(R"({"s": [{"k": 1}, {"k": 2, "x": [1, {"\"": 0, "\"": 1}]}]})"),
            R"(t.json: key 's[1].x[1].\"' appears twice (again at line 1, column 46; a key may be given once))");
  // The same key in two objects, and a key equal to a string value, are fine.
  EXPECT_EQ(error(R"({"a": {"k": 1}, "b": {"k": "k"}, "k": ["k"]})"), "");
}

}  // namespace
}  // namespace sea::io
