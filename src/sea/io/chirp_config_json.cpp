#include "sea/io/chirp_config_json.hpp"

#include <cmath>
#include <initializer_list>
#include <nlohmann/json.hpp>

#include "sea/io/atomic_file.hpp"
#include "sea/io/json_text.hpp"

namespace sea::io {

namespace {

using nlohmann::json;

class Fields {
 public:
  Fields(const json& obj, const std::string& origin, std::string prefix)
      : obj_(obj), origin_(origin), prefix_(std::move(prefix)) {}

  std::unexpected<Error> bad(const std::string& key, const std::string& what) const {
    return fail(ErrorCode::kInvalid, origin_ + ": key '" + prefix_ + key + "': " + what);
  }

  Result<void> only(std::initializer_list<const char*> known) const {
    for (auto it = obj_.begin(); it != obj_.end(); ++it) {
      if (!it.key().empty() && it.key()[0] == '_') continue;
      bool ok = false;
      for (const char* k : known) ok = ok || it.key() == k;
      if (!ok) {
        std::string list;
        for (const char* k : known) list += (list.empty() ? "" : ", ") + std::string(k);
        return bad(json_key_text(it.key()), "unknown key (expected one of: " + list + ")");
      }
    }
    return {};
  }

  Result<void> number(const char* key, float* out) const {
    if (!obj_.contains(key)) return {};
    const json& v = obj_.at(key);
    if (!v.is_number() || !std::isfinite(v.get<double>())) {
      return bad(key, "expected a finite number, got " + v.dump());
    }
    *out = static_cast<float>(v.get<double>());
    return {};
  }

  template <class Int>
  Result<void> integer(const char* key, long long lo, long long hi, Int* out) const {
    if (!obj_.contains(key)) return {};
    const json& v = obj_.at(key);
    if (!v.is_number_integer() || v.get<long long>() < lo || v.get<long long>() > hi) {
      return bad(key, "expected an integer " + std::to_string(lo) + ".." + std::to_string(hi) + ", got " + v.dump());
    }
    *out = static_cast<Int>(v.get<long long>());
    return {};
  }

  Result<void> text(const char* key, std::string* out) const {
    if (!obj_.contains(key)) return {};
    const json& v = obj_.at(key);
    if (!v.is_string()) return bad(key, "expected a string, got " + v.dump());
    *out = v.get<std::string>();
    return {};
  }

  Result<Fields> object(const char* key) const {
    static const json kEmpty = json::object();
    if (!obj_.contains(key)) return Fields(kEmpty, origin_, prefix_ + key + ".");
    const json& v = obj_.at(key);
    if (!v.is_object()) return bad(key, "expected an object {...}, got " + v.dump());
    return Fields(v, origin_, prefix_ + key + ".");
  }

  const json& raw() const { return obj_; }

 private:
  const json& obj_;
  const std::string& origin_;
  std::string prefix_;
};

#define SEA_TRY(expr)                                              \
  do {                                                             \
    if (auto r_ = (expr); !r_) return std::unexpected(r_.error()); \
  } while (false)

}  // namespace

device::ChirpParams ChirpConfig::default_chirp() {
  device::ChirpParams p;
  p.f0_hz = 0.1f;
  p.f1_hz = 20.0f;
  p.duration_s = 60.0f;
  p.amplitude = 200.0f;
  p.offset = 0.0f;
  p.fade_s = 1.0f;
  p.settle_s = 1.0f;
  p.sample_rate_hz = 1000;
  p.decimate = 1;
  p.repeat = 1;
  return p;
}

Result<ChirpConfig> parse_chirp_config(const std::string& text, const std::string& origin) {
  json doc;
  if (const auto e = parse_json_text(text, doc)) {  // also a number too large for a double (1e99999)
    return fail(ErrorCode::kParse, origin + ": not valid JSON: " + e->what);
  }
  if (!doc.is_object()) return fail(ErrorCode::kInvalid, origin + ": expected a JSON object {...}");
  ChirpConfig cfg;
  const Fields top(doc, origin, "");
  SEA_TRY(top.only({"format", "version", "chirp", "signals", "link"}));
  if (doc.contains("format") && doc["format"] != kChirpConfigFormat) {
    return top.bad("format", std::string("expected \"") + kChirpConfigFormat + "\", got " + doc["format"].dump());
  }
  if (doc.contains("version") && doc["version"] != 1) {
    return top.bad("version", "expected 1, got " + doc["version"].dump());
  }
  auto chirp = top.object("chirp");
  if (!chirp) return std::unexpected(chirp.error());
  SEA_TRY(chirp->only(
      {"f0_hz", "f1_hz", "duration_s", "amplitude", "offset", "fade_s", "settle_s", "rate_hz", "decimate", "repeat"}));
  device::ChirpParams& p = cfg.chirp;
  SEA_TRY(chirp->number("f0_hz", &p.f0_hz));
  SEA_TRY(chirp->number("f1_hz", &p.f1_hz));
  SEA_TRY(chirp->number("duration_s", &p.duration_s));
  SEA_TRY(chirp->number("amplitude", &p.amplitude));
  SEA_TRY(chirp->number("offset", &p.offset));
  SEA_TRY(chirp->number("fade_s", &p.fade_s));
  SEA_TRY(chirp->number("settle_s", &p.settle_s));
  SEA_TRY(chirp->integer("rate_hz", 1, 4294967295LL, &p.sample_rate_hz));
  SEA_TRY(chirp->integer("decimate", 1, 65535, &p.decimate));
  SEA_TRY(chirp->integer("repeat", 1, 65535, &p.repeat));
  auto signals = top.object("signals");
  if (!signals) return std::unexpected(signals.error());
  SEA_TRY(signals->only({"u_name", "u_unit", "y_name", "y_unit"}));
  SEA_TRY(signals->text("u_name", &cfg.u_name));
  SEA_TRY(signals->text("u_unit", &cfg.u_unit));
  SEA_TRY(signals->text("y_name", &cfg.y_name));
  SEA_TRY(signals->text("y_unit", &cfg.y_unit));
  auto link = top.object("link");
  if (!link) return std::unexpected(link.error());
  SEA_TRY(link->only({"baud"}));
  SEA_TRY(link->integer("baud", 1, 4000000, &cfg.baud));
  return cfg;
}

Result<ChirpConfig> read_chirp_config(const std::string& path) {
  auto text = read_file(path);
  if (!text) return std::unexpected(text.error());
  return parse_chirp_config(*text, path);
}

}  // namespace sea::io
