#include "sea/io/json_reader.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <nlohmann/json.hpp>

#include "sea/io/json_text.hpp"

namespace sea::io {
namespace {

using nlohmann::json;

// A shown value is cut near this many bytes: enough for a number, a word or a short array, and a message
// that still fits a terminal line with its file and key.
constexpr std::size_t kShownBytes = 60;
// Objects and arrays are shown this many levels deep ("[[1, 2], [...]]"); the walk is recursive, so the
// limit is also what keeps a deeply nested value from overflowing the stack.
constexpr int kShownDepth = 2;

std::string number_text(double v) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

std::string scalar_text(const json& v) {
  if (v.is_number_float() && !std::isfinite(v.get<double>())) return number_text(v.get<double>());  // not "null"
  return v.dump(-1, ' ', false, json::error_handler_t::replace);
}

void put_shown(const json& v, int depth, std::string& out) {
  if (!v.is_structured()) {
    out += scalar_text(v);
    return;
  }
  const bool object = v.is_object();
  if (v.empty()) {
    out += object ? "{}" : "[]";
    return;
  }
  if (depth == 0) {
    out += object ? "{...}" : "[...]";
    return;
  }
  out += object ? '{' : '[';
  bool first = true;
  for (auto it = v.begin(); it != v.end(); ++it) {
    if (!first) out += ", ";
    first = false;
    if (out.size() > kShownBytes) {
      out += "...";
      break;
    }
    if (object) out += scalar_text(json(it.key())) + ": ";
    put_shown(*it, depth - 1, out);
  }
  out += object ? '}' : ']';
}

// Cuts s after about `bytes` bytes (not inside a UTF-8 character), marking the cut with "...".
std::string shortened(std::string s, std::size_t bytes) {
  if (s.size() <= bytes + 8) return s;
  std::size_t cut = bytes;
  while (cut > 0 && (static_cast<unsigned char>(s[cut]) & 0xC0) == 0x80) --cut;
  s.resize(cut);
  return s + "...";
}

std::string shown_value(const json& v) {
  std::string out;
  put_shown(v, kShownDepth, out);
  return shortened(std::move(out), kShownBytes);
}

// "line 4, column 3" of the byte at `offset` (0-based).
std::string line_column(const std::string& text, std::size_t offset) {
  std::size_t line = 1;
  std::size_t col = 1;
  for (std::size_t i = 0; i < offset && i < text.size(); ++i) {
    if (text[i] == '\n') {
      ++line;
      col = 1;
    } else {
      ++col;
    }
  }
  return "line " + std::to_string(line) + ", column " + std::to_string(col);
}

// nlohmann's reason without its "[json.exception.parse_error.101] parse error at line 1, column 2: " prefix.
std::string parse_reason(const std::string& what) {
  std::string s = what;
  if (const auto end = s.find("] "); s.starts_with("[json.exception.") && end != std::string::npos) {
    s.erase(0, end + 2);
  }
  if (s.starts_with("parse error")) {
    if (const auto colon = s.find(": "); colon != std::string::npos) s.erase(0, colon + 2);
  }
  return shortened(std::move(s), 2 * kShownBytes);  // nlohmann quotes the whole token: a 5000-digit number
}

std::string or_list(const char* const* names, std::size_t n) {
  std::string out;
  for (std::size_t i = 0; i < n; ++i) {
    if (i > 0) out += i + 1 == n ? " or " : ", ";
    out += scalar_text(json(names[i]));
  }
  return out;
}

}  // namespace

std::string Range::text() const {
  const bool has_lo = std::isfinite(lo);
  const bool has_hi = std::isfinite(hi);
  if (has_lo && has_hi) {
    return std::string(" in ") + (lo_open ? "(" : "[") + number_text(lo) + ", " + number_text(hi) +
           (hi_open ? ")" : "]");
  }
  if (has_lo) return std::string(lo_open ? " > " : " >= ") + number_text(lo);
  if (has_hi) return std::string(hi_open ? " < " : " <= ") + number_text(hi);
  return "";
}

Error field_error(const std::string& origin, const char* noun, const std::string& path, const std::string& what) {
  if (path.empty()) return Error{ErrorCode::kInvalid, origin + ": " + what};
  return Error{ErrorCode::kInvalid, origin + ": " + noun + " '" + path + "': " + what};
}

// ---- JsonReader

JsonReader::JsonReader(const std::string& text, std::string origin, const char* noun)
    : owned_(std::make_unique<json>()), doc_(owned_.get()), origin_(std::move(origin)), noun_(noun) {
  if (const auto e = parse_json_text(text, *owned_)) {
    // e->byte is 1-based, just past the offending character.
    const std::size_t at = e->byte > 0 ? e->byte - 1 : 0;
    if (e->duplicate_key) {
      error_ =
          Error{ErrorCode::kParse, origin_ + ": " + noun_ + " '" + *e->duplicate_key + "' appears twice (again at " +
                                       line_column(text, at) + "; a key may be given once)"};
    } else {
      error_ = Error{ErrorCode::kParse,
                     origin_ + ": not valid JSON at " + line_column(text, at) + ": " + parse_reason(e->what)};
    }
  }
}

JsonReader::JsonReader(const json* doc, std::string origin, const char* noun)
    : doc_(doc), origin_(std::move(origin)), noun_(noun) {}

JsonReader::~JsonReader() = default;

JsonNode JsonReader::root() {
  if (ok() && !doc_->is_object()) fail("expected a JSON object {...} at the top level");
  return JsonNode(this, ok() ? doc_ : nullptr, "", ok() ? JsonNode::State::kPresent : JsonNode::State::kSilent);
}

void JsonReader::fail(const std::string& what, ErrorCode code) {
  if (!error_) error_ = Error{code, origin_ + ": " + what};
}

void JsonReader::fail_at(const std::string& path, const std::string& what) {
  if (!error_) error_ = field_error(origin_, noun_, path, what);
}

Result<void> JsonReader::status() const {
  if (error_) return std::unexpected(*error_);
  return {};
}

// ---- JsonNode: walking

JsonNode JsonNode::operator[](std::string_view key) {
  std::string path = path_.empty() ? std::string(key) : path_ + "." + std::string(key);
  if (!reader_->ok() || state_ == State::kSilent) return JsonNode(reader_, nullptr, std::move(path), State::kSilent);
  if (state_ == State::kMissing) {
    if (required_) begin("an object {...}");
    return JsonNode(reader_, nullptr, std::move(path), State::kSilent);
  }
  if (!value_->is_object()) {
    wrong("an object {...}");
    return JsonNode(reader_, nullptr, std::move(path), State::kSilent);
  }
  if (asked_.empty()) asked_.reserve(16);  // the keys of one object: one allocation, not five
  if (std::find(asked_.begin(), asked_.end(), key) == asked_.end()) asked_.emplace_back(key);
  const auto it = value_->find(key);
  if (it == value_->end()) return JsonNode(reader_, nullptr, std::move(path), State::kMissing);
  return JsonNode(reader_, &*it, std::move(path), State::kPresent);
}

JsonNode JsonNode::operator[](std::size_t index) const {
  std::string path = path_ + "[" + std::to_string(index) + "]";
  if (begin_lazy([] { return std::string("an array"); }) == nullptr) {
    return JsonNode(reader_, nullptr, std::move(path), State::kSilent);
  }
  if (!value_->is_array()) {
    wrong("an array");
    return JsonNode(reader_, nullptr, std::move(path), State::kSilent);
  }
  if (index >= value_->size()) return JsonNode(reader_, nullptr, std::move(path), State::kMissing);
  return JsonNode(reader_, &(*value_)[index], std::move(path), State::kPresent);
}

std::size_t JsonNode::size(const char* elements) const {
  const auto what = [&] { return std::string("an array of ") + elements; };
  if (begin_lazy(what) == nullptr) return 0;
  if (!value_->is_array()) {
    wrong(what());
    return 0;
  }
  return value_->size();
}

bool JsonNode::is_array() const { return value_ != nullptr && value_->is_array(); }

bool JsonNode::is_string() const { return reader_->ok() && value_ != nullptr && value_->is_string(); }

JsonNode JsonNode::required() const {
  JsonNode n(reader_, value_, path_, state_);
  n.required_ = true;
  return n;
}

std::string JsonNode::shown() const { return value_ == nullptr ? std::string() : shown_value(*value_); }

const json* JsonNode::begin(const std::string& expected_if_missing) const {
  if (!reader_->ok() || state_ == State::kSilent) return nullptr;
  if (state_ == State::kMissing) {
    if (required_) reader_->fail_at(path_, "missing (expected " + expected_if_missing + ")");
    return nullptr;
  }
  return value_;
}

bool JsonNode::wrong(const std::string& expected) const {
  reader_->fail_at(path_, "expected " + expected + ", got " + shown());
  return false;
}

void JsonNode::fail(const std::string& what) const { reader_->fail_at(path_, what); }

void JsonNode::done() {
  if (begin_lazy([] { return std::string("an object {...}"); }) == nullptr) return;
  if (!value_->is_object()) {
    wrong("an object {...}");
    return;
  }
  for (auto it = value_->begin(); it != value_->end(); ++it) {
    const std::string& key = it.key();
    if (!key.empty() && key[0] == '_') continue;  // documentation: "_doc", "_about"
    if (std::find(asked_.begin(), asked_.end(), key) != asked_.end()) continue;
    std::string list;
    for (const std::string& k : asked_) list += (list.empty() ? "" : ", ") + k;
    const std::string shown_key = json_key_text(key);
    reader_->fail_at(path_.empty() ? shown_key : path_ + "." + shown_key,
                     list.empty() ? "unknown key (expected none here)" : "unknown key (expected one of: " + list + ")");
    return;
  }
}

// ---- JsonNode: reading

bool JsonNode::read(double* out, Range range) {
  const auto expected = [&] { return "a number" + range.text(); };
  const json* v = begin_lazy(expected);
  if (v == nullptr) return false;
  if (!v->is_number()) return wrong(expected());
  const double x = v->get<double>();
  if (!std::isfinite(x)) return wrong("a finite number" + range.text());  // only from a document built in code
  if (!range.contains(x)) return wrong(expected());
  *out = x;
  return true;
}

bool JsonNode::read(float* out, Range range) {
  double x = 0.0;
  if (!read(&x, range)) return false;
  if (std::abs(x) > static_cast<double>(std::numeric_limits<float>::max())) {
    return wrong("a number" + range.text() + " that fits a float (|x| <= 3.4e+38)");
  }
  *out = static_cast<float>(x);
  return true;
}

bool JsonNode::read_integer(std::int64_t* out, IntRange range) {
  const auto expected = [&] {
    if (range.lo == std::numeric_limits<std::int64_t>::lowest() && range.hi == std::numeric_limits<std::int64_t>::max())
      return std::string("an integer");
    return "an integer " + std::to_string(range.lo) + ".." + std::to_string(range.hi);
  };
  const json* v = begin_lazy(expected);
  if (v == nullptr) return false;
  std::int64_t x = 0;
  if (v->is_number_unsigned()) {
    const auto u = v->get<std::uint64_t>();
    if (u > static_cast<std::uint64_t>(std::numeric_limits<std::int64_t>::max())) return wrong(expected());
    x = static_cast<std::int64_t>(u);
  } else if (v->is_number_integer()) {
    x = v->get<std::int64_t>();
  } else if (v->is_number_float()) {
    // A whole number written as 2.0 or 2e3; compared as a double before the cast, which is exact then.
    const double d = v->get<double>();
    if (!std::isfinite(d) || d != std::floor(d) || d < static_cast<double>(range.lo) ||
        d > static_cast<double>(range.hi) || std::abs(d) >= 9.2e18) {
      return wrong(expected());
    }
    x = static_cast<std::int64_t>(d);
  } else {
    return wrong(expected());
  }
  if (x < range.lo || x > range.hi) return wrong(expected());
  *out = x;
  return true;
}

bool JsonNode::read(bool* out) {
  const json* v = begin_lazy([] { return std::string("true or false"); });
  if (v == nullptr) return false;
  if (!v->is_boolean()) return wrong("true or false");
  *out = v->get<bool>();
  return true;
}

bool JsonNode::read(std::string* out) {
  const json* v = begin_lazy([] { return std::string("a string"); });
  if (v == nullptr) return false;
  if (!v->is_string()) return wrong("a string");
  *out = v->get<std::string>();
  return true;
}

bool JsonNode::read(std::complex<double>* out) {
  const char* what = "a number or [re, im]";
  const json* v = begin_lazy([&] { return std::string(what); });
  if (v == nullptr) return false;
  const auto finite_number = [](const json& x) { return x.is_number() && std::isfinite(x.get<double>()); };
  if (finite_number(*v)) {
    *out = {v->get<double>(), 0.0};
    return true;
  }
  if (v->is_array() && v->size() == 2 && finite_number((*v)[0]) && finite_number((*v)[1])) {
    *out = {(*v)[0].get<double>(), (*v)[1].get<double>()};
    return true;
  }
  return wrong(what);
}

bool JsonNode::read_choice(const char* const* names, std::size_t n, std::size_t* index) {
  const json* v = begin_lazy([&] { return or_list(names, n); });
  if (v == nullptr) return false;
  if (v->is_string()) {
    const auto& s = v->get_ref<const std::string&>();
    for (std::size_t i = 0; i < n; ++i) {
      if (s == names[i]) {
        *index = i;
        return true;
      }
    }
  }
  return wrong(or_list(names, n));
}

bool JsonNode::expect(std::string_view text) {
  const auto what = [&] { return scalar_text(json(std::string(text))); };
  const json* v = begin_lazy(what);
  if (v == nullptr) return false;
  if (!v->is_string() || v->get_ref<const std::string&>() != text) return wrong(what());
  return true;
}

bool JsonNode::expect_version(int version) {
  std::int64_t v = 0;
  if (!read_integer(&v, {std::numeric_limits<std::int64_t>::lowest(), std::numeric_limits<std::int64_t>::max()})) {
    return false;
  }
  if (v != version) {
    fail("this tool reads version " + std::to_string(version) + ", got " + shown());
    return false;
  }
  return true;
}

bool JsonNode::expect_version(int oldest, int newest, int* out) {
  std::int64_t v = 0;
  if (!read_integer(&v, {std::numeric_limits<std::int64_t>::lowest(), std::numeric_limits<std::int64_t>::max()})) {
    return false;
  }
  if (v < oldest || v > newest) {
    fail("this tool reads versions " + std::to_string(oldest) + " to " + std::to_string(newest) + ", got " + shown());
    return false;
  }
  *out = static_cast<int>(v);
  return true;
}

}  // namespace sea::io
