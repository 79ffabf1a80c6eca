#include "sea/link/reference_spec.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <optional>
#include <string_view>

#include "sea/base/format.hpp"

namespace sea::link {
namespace {

std::optional<double> parse_number(std::string_view s) {
  while (!s.empty() && s.front() == ' ') s.remove_prefix(1);
  while (!s.empty() && s.back() == ' ') s.remove_suffix(1);
  if (!s.empty() && s.front() == '+') s.remove_prefix(1);
  if (s.empty()) return std::nullopt;
  double v = 0.0;
  const auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (ec != std::errc() || ptr != s.data() + s.size()) return std::nullopt;
  return v;
}

std::unexpected<Error> bad(const std::string& text, const std::string& why) {
  return fail(ErrorCode::kInvalid,
              "--reference '" + text + "': " + why +
                  " (expected step:A[@t0], sine:A,f[@t0], square:A,f[@t0], chirp:A,f0,f1,T[@t0], zero or "
                  "file:REF.csv)");
}

}  // namespace

Result<ReferenceSpec> parse_reference_spec(const std::string& text) {
  ReferenceSpec spec;
  spec.text = text;
  const std::string_view all(text);
  if (all == "zero" || all == "zero:" || all == "none") {
    spec.params.kind = device::ReferenceKind::kZero;
    return spec;
  }
  const size_t colon = all.find(':');
  if (colon == std::string_view::npos) return bad(text, "no ':' after the kind");
  const std::string_view kind = all.substr(0, colon);
  std::string_view rest = all.substr(colon + 1);
  if (kind == "file") {
    if (rest.empty()) return bad(text, "empty file path");
    spec.file = std::string(rest);
    spec.params.kind = device::ReferenceKind::kTable;
    spec.params.amplitude = 0.0f;
    return spec;
  }
  // Each kind's values by name, for the messages ("f1 is not a number").
  device::ReferenceKind k{};
  std::vector<const char*> names;
  if (kind == "step") {
    k = device::ReferenceKind::kStep;
    names = {"A"};
  } else if (kind == "sine") {
    k = device::ReferenceKind::kSine;
    names = {"A", "f"};
  } else if (kind == "square") {
    k = device::ReferenceKind::kSquare;
    names = {"A", "f"};
  } else if (kind == "chirp") {
    k = device::ReferenceKind::kChirp;
    names = {"A", "f0", "f1", "T"};
  } else {
    return bad(text, "unknown kind '" + std::string(kind) + "'");
  }
  double start_s = 0.0;
  if (const size_t at = rest.find('@'); at != std::string_view::npos) {
    const auto t0 = parse_number(rest.substr(at + 1));
    if (!t0) return bad(text, "the start time after '@' is not a number");
    if (!std::isfinite(*t0) || *t0 < 0.0) return bad(text, "the start time must be finite and >= 0");
    start_s = *t0;
    rest = rest.substr(0, at);
  }
  std::vector<double> values;
  while (true) {
    const size_t comma = rest.find(',');
    const std::string name =
        values.size() < names.size() ? std::string(names[values.size()]) : "value " + std::to_string(values.size() + 1);
    const auto v = parse_number(rest.substr(0, comma));
    if (!v) return bad(text, name + " is not a number");
    if (!std::isfinite(*v)) return bad(text, name + " is not finite");
    values.push_back(*v);
    if (comma == std::string_view::npos) break;
    rest = rest.substr(comma + 1);
  }
  if (values.size() != names.size()) {
    std::string list;
    for (const char* n : names) list += (list.empty() ? "" : ",") + std::string(n);
    return bad(text, std::string(kind) + " takes " + std::to_string(names.size()) + " value" +
                         (names.size() == 1 ? "" : "s") + " (" + list + "), got " + std::to_string(values.size()));
  }
  spec.params.kind = k;
  spec.params.amplitude = static_cast<float>(values[0]);
  spec.params.start_s = static_cast<float>(start_s);
  if (k == device::ReferenceKind::kChirp) {
    // Nyquist is the controller's business (its sample rate): the app checks it with device::validate().
    if (!(values[1] > 0.0)) return bad(text, "the start frequency f0 must be > 0 Hz");
    if (!(values[2] > 0.0)) return bad(text, "the end frequency f1 must be > 0 Hz");
    if (!(values[3] > 0.0)) return bad(text, "the sweep time T must be > 0 s");
    spec.params.frequency_hz = static_cast<float>(values[1]);
    spec.params.frequency_end_hz = static_cast<float>(values[2]);
    spec.params.sweep_s = static_cast<float>(values[3]);
  } else if (names.size() == 2) {
    if (!(values[1] > 0.0)) return bad(text, "the frequency must be > 0 Hz");
    spec.params.frequency_hz = static_cast<float>(values[1]);
  }
  return spec;
}

Result<ReferenceTableFit> fit_reference_table(std::span<const double> t_s, std::span<const double> r,
                                              std::size_t max_points) {
  max_points = std::clamp<std::size_t>(max_points, 2, device::kMaxReferencePoints);
  if (t_s.empty()) return fail(ErrorCode::kInvalid, "reference file: no samples");
  if (t_s.size() != r.size()) return fail(ErrorCode::kInvalid, "reference file: t and r differ in length");
  for (size_t i = 0; i < t_s.size(); ++i) {
    const std::string where = "reference file: sample " + std::to_string(i + 1);
    if (!std::isfinite(t_s[i]) || !std::isfinite(r[i])) return fail(ErrorCode::kInvalid, where + " is not finite");
    if (t_s[i] < 0.0) return fail(ErrorCode::kInvalid, where + ": t is negative");
    if (i > 0 && !(t_s[i] > t_s[i - 1])) {
      return fail(ErrorCode::kInvalid, where +
                                           ": t is not strictly increasing (a step needs two "
                                           "distinct times, e.g. 0.999 and 1.0)");
    }
  }
  ReferenceTableFit fit;
  fit.source_points = t_s.size();
  std::vector<size_t> keep;
  if (t_s.size() <= max_points) {
    for (size_t i = 0; i < t_s.size(); ++i) keep.push_back(i);
  } else {
    fit.resampled = true;
    keep = {0, t_s.size() - 1};
    // Greedy refinement: add the sample the current polyline misses most, until the table is full.
    while (keep.size() < max_points) {
      double worst = -1.0;
      size_t worst_i = 0;
      for (size_t seg = 0; seg + 1 < keep.size(); ++seg) {
        const size_t a = keep[seg];
        const size_t b = keep[seg + 1];
        for (size_t i = a + 1; i < b; ++i) {
          const double w = (t_s[i] - t_s[a]) / (t_s[b] - t_s[a]);
          const double err = std::fabs(r[a] + w * (r[b] - r[a]) - r[i]);
          if (err > worst) {
            worst = err;
            worst_i = i;
          }
        }
      }
      if (worst <= 0.0) break;  // already exact: the rest lie on the polyline
      keep.insert(std::upper_bound(keep.begin(), keep.end(), worst_i), worst_i);
    }
  }
  fit.table.count = static_cast<uint8_t>(keep.size());
  for (size_t j = 0; j < keep.size(); ++j) {
    fit.table.points[j] = device::ReferencePoint{static_cast<float>(t_s[keep[j]]), static_cast<float>(r[keep[j]])};
  }
  // Worst deviation of the table the device will use (with its float values) from the file.
  for (size_t seg = 0; seg + 1 < keep.size(); ++seg) {
    const size_t a = keep[seg];
    const size_t b = keep[seg + 1];
    for (size_t i = a + 1; i < b; ++i) {
      const double w = (t_s[i] - t_s[a]) / (t_s[b] - t_s[a]);
      fit.max_error = std::max(fit.max_error, std::fabs(r[a] + w * (r[b] - r[a]) - r[i]));
    }
  }
  return fit;
}

std::string describe(const device::ReferenceParams& p, const device::ReferenceTable& table) {
  const std::string from = p.start_s > 0.0f ? " from " + strf("%g", static_cast<double>(p.start_s)) + " s" : "";
  switch (p.kind) {
    case device::ReferenceKind::kZero: return "zero";
    case device::ReferenceKind::kStep:
      return "step " + strf("%g", static_cast<double>(p.amplitude)) + " at " +
             strf("%g", static_cast<double>(p.start_s)) + " s";
    case device::ReferenceKind::kSine:
      return "sine " + strf("%g", static_cast<double>(p.amplitude)) + " at " +
             strf("%g", static_cast<double>(p.frequency_hz)) + " Hz" + from;
    case device::ReferenceKind::kSquare:
      return "square " + strf("%g", static_cast<double>(p.amplitude)) + " at " +
             strf("%g", static_cast<double>(p.frequency_hz)) + " Hz" + from;
    case device::ReferenceKind::kTable: return "table of " + std::to_string(table.count) + " points" + from;
    case device::ReferenceKind::kChirp:
      return "chirp " + strf("%g", static_cast<double>(p.amplitude)) + " from " +
             strf("%g", static_cast<double>(p.frequency_hz)) + " to " +
             strf("%g", static_cast<double>(p.frequency_end_hz)) + " Hz in " +
             strf("%g", static_cast<double>(p.sweep_s)) + " s, repeated" + from;
  }
  return "unknown";
}

}  // namespace sea::link
