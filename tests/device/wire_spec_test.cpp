// The wire spec (src/sea/device/README.md) against the code: the message tables against kSchema and the
// message ids, the controller parameter blob table against encode(), byte by byte. A layout change that
// is not written into the spec fails here, so a second implementation written from the README alone
// (tests/spec_client/) stays right.
#include <gtest/gtest.h>

#include <cstdio>
#include <cstring>
#include <map>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

#include "sea/base/fields.hpp"
#include "sea/device/controller.hpp"
#include "sea/device/protocol.hpp"
#include "sea/device/schema_parse.hpp"
#include "sea/device/wire_bytes.hpp"

namespace sea::device {
namespace {

std::string read_spec() {
  std::FILE* f = std::fopen(SEA_SOURCE_DIR "/src/sea/device/README.md", "r");
  if (f == nullptr) return {};
  std::string text;
  char buf[4096];
  for (size_t n; (n = std::fread(buf, 1, sizeof buf, f)) > 0;) text.append(buf, n);
  std::fclose(f);
  return text;
}

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> out;
  size_t start = 0;
  while (start < text.size()) {
    size_t end = text.find('\n', start);
    if (end == std::string::npos) end = text.size();
    out.push_back(text.substr(start, end - start));
    start = end + 1;
  }
  return out;
}

std::string trim(std::string_view s) {
  while (!s.empty() && s.front() == ' ') s.remove_prefix(1);
  while (!s.empty() && s.back() == ' ') s.remove_suffix(1);
  return std::string(s);
}

// "| a | b | c |" -> {"a", "b", "c"} (a "\|" inside a cell is not a separator).
std::vector<std::string> cells(const std::string& line) {
  std::vector<std::string> out;
  std::string cur;
  for (size_t i = 1; i < line.size(); ++i) {
    if (line[i] == '\\' && i + 1 < line.size() && line[i + 1] == '|') {
      cur += '|';
      ++i;
    } else if (line[i] == '|') {
      out.push_back(trim(cur));
      cur.clear();
    } else {
      cur += line[i];
    }
  }
  return out;
}

struct Field {
  size_t offset;
  std::string name;
  std::string type;
};

// "0: u_max f32, 4: y_max f32 (note), 8: n bytes" -> fields; "(none)" -> none.
std::vector<Field> parse_payload(const std::string& text) {
  std::vector<Field> out;
  if (text == "(none)") return out;
  size_t i = 0;
  while (i < text.size()) {
    size_t colon = text.find(": ", i);
    if (colon == std::string::npos) break;
    const size_t offset = std::stoul(text.substr(i, colon - i));
    // The entry runs to the next ", <digits>: " (or the end).
    size_t end = colon + 2;
    size_t next = std::string::npos;
    for (size_t k = end; k + 1 < text.size(); ++k) {
      if (text[k] == ',' && text[k + 1] == ' ') {
        size_t d = k + 2;
        while (d < text.size() && std::isdigit(static_cast<unsigned char>(text[d]))) ++d;
        if (d > k + 2 && d < text.size() && text[d] == ':') {
          next = k;
          break;
        }
      }
    }
    const std::string entry = text.substr(end, next == std::string::npos ? std::string::npos : next - end);
    const size_t sp = entry.find(' ');
    std::string name = entry.substr(0, sp);
    std::string type = sp == std::string::npos ? "" : entry.substr(sp + 1);
    type = type.substr(0, type.find(' '));
    if (type == "bytes") {  // "n bytes": the byte run counted by the field n
      type = "u8[" + name + "]";
      name = "bytes";
    }
    out.push_back({offset, name, type});
    if (next == std::string::npos) break;
    i = next + 2;
  }
  return out;
}

// kSchema's entry for `name`: its fields in wire order with offsets.
std::vector<Field> schema_fields(std::string_view name, bool* found) {
  std::vector<Field> out;
  *found = false;
  std::string_view rest = kSchema;
  while (!rest.empty()) {
    const size_t end = rest.find(';');
    std::string_view entry = rest.substr(0, end);
    rest.remove_prefix(end + 1);
    const size_t sp = entry.find(' ');
    if (entry.substr(0, sp) != name) continue;
    *found = true;
    if (sp == std::string_view::npos) return out;
    entry.remove_prefix(sp + 1);
    size_t offset = 0;
    while (!entry.empty()) {
      const size_t next = entry.find(' ');
      const std::string_view f = entry.substr(0, next);
      const size_t colon = f.find(':');
      const std::string type(f.substr(colon + 1));
      out.push_back({offset, std::string(f.substr(0, colon)), type});
      offset += schema_detail::type_size(type);
      if (next == std::string_view::npos) break;
      entry.remove_prefix(next + 1);
    }
    return out;
  }
  return out;
}

TEST(WireSpec, EveryMessageTableRowMatchesTheSchemaAndTheId) {
  const std::string spec = read_spec();
  ASSERT_FALSE(spec.empty());
  int rows = 0;
  for (const std::string& line : lines_of(spec)) {
    if (line.rfind("| 0x", 0) != 0) continue;
    const auto c = cells(line);
    ASSERT_EQ(c.size(), 4u) << line;
    const auto id = static_cast<MsgId>(std::stoul(c[0], nullptr, 16));
    EXPECT_STREQ(to_string(id), c[1].c_str()) << "id " << c[0];
    bool found = false;
    const auto want = schema_fields(c[1], &found);
    ASSERT_TRUE(found) << c[1] << " is not in kSchema";
    const auto got = parse_payload(c[2]);
    ASSERT_EQ(got.size(), want.size()) << line;
    for (size_t i = 0; i < got.size(); ++i) {
      EXPECT_EQ(got[i].offset, want[i].offset) << c[1] << "." << want[i].name;
      EXPECT_EQ(got[i].name, want[i].name) << c[1];
      EXPECT_EQ(got[i].type, want[i].type) << c[1] << "." << want[i].name;
    }
    size_t fixed = 0;
    for (const auto& f : want) fixed += schema_detail::type_size(f.type);
    const std::string bytes = c[3];
    const bool variable = bytes.find('n') != std::string::npos;
    EXPECT_EQ(std::stoul(bytes), fixed) << c[1] << (variable ? " (fixed part)" : "");
    ++rows;
  }
  // Every message of kSchema has its row.
  int schema_messages = 0;
  for (const char ch : kSchema) schema_messages += ch == ';' ? 1 : 0;
  EXPECT_EQ(rows, schema_messages);
}

// Sets every scalar of v to a value no other field has (integers and floats count up from 1, a float with a
// quarter added; bools true, enums their second kind), walking the record's own field list, so that a field the
// table puts at another field's offset reads a wrong value, and a new field gets its own value unasked.
template <class T>
void set_distinct(T& v, int& next) {
  if constexpr (base::HasFieldList<T>) {
    base::for_each_field(v, [&](const char*, auto& f) { set_distinct(f, next); });
  } else if constexpr (requires {
                         v.size();
                         v[0];
                       }) {
    for (auto& e : v) set_distinct(e, next);
  } else if constexpr (std::is_same_v<T, bool>) {
    v = true;
  } else if constexpr (std::is_enum_v<T>) {
    v = static_cast<T>(1);
  } else if constexpr (std::is_floating_point_v<T>) {
    v = static_cast<T>(next++) + 0.25f;
  } else {
    v = static_cast<T>(next++);
  }
}

ControllerParams distinct_params() {
  ControllerParams p;
  int next = 1;
  set_distinct(p, next);
  EXPECT_LT(next, 256) << "the counter must fit the one-byte fields";
  return p;
}

std::map<std::string, std::vector<double>> expected_values(const ControllerParams& p) {
  std::map<std::string, std::vector<double>> m;
  m["magic"] = {'S', 'C'};
  m["version"] = {kParamSchemaVersion};
  m["order"] = {static_cast<double>(p.order)};
  m["sample_rate_hz"] = {static_cast<double>(p.sample_rate_hz)};
  for (const auto& row : p.a_d) {
    for (const float v : row) m["a_d"].push_back(v);
  }
  for (const float v : p.b_d) m["b_d"].push_back(v);
  for (const float v : p.c) m["c"].push_back(v);
  for (const float v : p.k) m["k"].push_back(v);
  for (const float v : p.observer_l) m["observer_l"].push_back(v);
  for (const float v : p.s_weight) m["s_weight"].push_back(v);
  m["feedforward"] = {p.feedforward};
  m["estimator"] = {static_cast<double>(p.estimator)};
  m["deriv_pole"] = {p.deriv_pole};
  m["eso_l_d"] = {p.eso_l_d};
  m["glr_enabled"] = {p.glr_enabled ? 1.0 : 0.0};
  m["glr_window"] = {static_cast<double>(p.glr_window)};
  m["glr_min_onset"] = {static_cast<double>(p.glr_min_onset)};
  m["glr_threshold"] = {p.glr_threshold};
  m["glr_innovation_var"] = {p.glr_innovation_var};
  m["glr_min_size"] = {p.glr_min_size};
  m["ismc_enabled"] = {p.ismc_enabled ? 1.0 : 0.0};
  m["switching"] = {static_cast<double>(p.switching)};
  m["boundary_layer"] = {p.boundary_layer};
  m["dmax_policy"] = {static_cast<double>(p.dmax_policy)};
  m["d_max"] = {p.d_max};
  m["dob_ratio"] = {p.dob_ratio};
  m["d_floor"] = {p.d_floor};
  m["dob_enabled"] = {p.dob_enabled ? 1.0 : 0.0};
  for (const auto* f : {&p.q_u, &p.q_over_pn}) {
    const std::string name = f == &p.q_u ? "q_u" : "q_over_pn";
    m[name + ".n_sections"] = {static_cast<double>(f->n_sections)};
    for (const auto& s : f->sections) {
      for (const float v : {s.b0, s.b1, s.b2, s.a1, s.a2}) m[name + ".sections"].push_back(v);
    }
  }
  m["u_max"] = {p.u_max};
  m["y_max"] = {p.y_max};
  m["coulomb_positive"] = {p.coulomb_positive};
  m["coulomb_negative"] = {p.coulomb_negative};
  m["friction_band"] = {p.friction_band};
  return m;
}

TEST(WireSpec, TheParameterBlobTableIsWhatEncodeWrites) {
  const std::string spec = read_spec();
  const size_t at = spec.find("### The controller parameter blob");
  ASSERT_NE(at, std::string::npos);
  const ControllerParams p = distinct_params();
  std::vector<uint8_t> blob(kParamBytes);
  ASSERT_EQ(encode(p, blob.data(), blob.size()), kParamBytes);
  auto expected = expected_values(p);

  size_t offset = 0;
  int rows = 0;
  bool in_table = false;
  for (const std::string& line : lines_of(spec.substr(at))) {
    if (line.rfind("| offset", 0) == 0) {
      in_table = true;
      continue;
    }
    if (!in_table || line.rfind("|---", 0) == 0) continue;
    if (line.rfind("|", 0) != 0) break;  // the end of the table
    const auto c = cells(line);
    ASSERT_GE(c.size(), 3u) << line;
    const size_t row_offset = std::stoul(c[0]);
    EXPECT_EQ(row_offset, offset) << c[1] << ": the table must tile the blob without gaps";
    const std::string& type = c[2];
    const size_t bracket = type.find('[');
    const std::string base = type.substr(0, bracket);
    const size_t count = bracket == std::string::npos ? 1 : std::stoul(type.substr(bracket + 1));
    const size_t size = base == "u8" ? 1 : base == "u16" ? 2 : 4;
    ASSERT_TRUE(expected.count(c[1])) << "the blob has no field " << c[1];
    const std::vector<double>& want = expected[c[1]];
    ASSERT_EQ(want.size(), count) << c[1];
    ASSERT_LE(row_offset + size * count, blob.size()) << c[1];
    WireReader r(blob.data() + row_offset, size * count);
    for (size_t i = 0; i < count; ++i) {
      double v = 0.0;
      if (base == "u8") v = r.u8();
      if (base == "u16") v = r.u16();
      if (base == "u32") v = r.u32();
      if (base == "f32") v = r.f32();
      EXPECT_EQ(v, want[i]) << c[1] << "[" << i << "] at offset " << row_offset + size * i;
    }
    expected.erase(c[1]);
    offset = row_offset + size * count;
    ++rows;
  }
  EXPECT_EQ(offset, kParamBytes) << "the table must cover the whole blob";
  EXPECT_TRUE(expected.empty()) << "fields missing from the table, e.g. " << expected.begin()->first;
  EXPECT_NE(spec.find("always **" + std::to_string(kParamBytes) + " bytes**"), std::string::npos);
  EXPECT_GT(rows, 20);
}

}  // namespace
}  // namespace sea::device
