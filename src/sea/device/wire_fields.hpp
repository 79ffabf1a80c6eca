// Field visitors: each record of the wire (ControllerParams, every protocol message) lists its fields once,
// in wire order, in a visit_fields() overload beside the struct, in the style of moteus' Serialize(Archive*):
//
//   template <class V, RecordOf<SetLimitsCmd> M>
//   constexpr void visit_fields(V& v, M& m) {
//     v("u_max", m.u_max);
//     v("y_max", m.y_max);
//     v("watchdog_ms", m.watchdog_ms);
//   }
//
// M is the record or the const record, so one list serves readers and writers. Everything that walks a
// record goes through that list: the encoder and decoder (FieldWriter, FieldReader over wire_bytes.hpp),
// the payload size (wire_size_of, at compile time), the protocol's schema text and hash (protocol.hpp), the
// JSON writer and reader of the controller parameters (io/controller_json.cpp). Adding a field is one line.
//
// A field is a scalar (uint8_t, uint16_t, uint32_t, float, bool, char, or an enum whose underlying type is
// one byte), a std::array of fields, or a nested record (a type with its own visit_fields). A variable
// run of bytes is ByteRun (a byte array and the count field before it; only the first n bytes travel).
// v(name, field, Range{lo, hi}) adds the range a text reader checks for an integer field; the binary wire
// ignores it. An enum E with a constexpr enum_max(E) overload (found by ADL) is range-checked by
// FieldReader (bad_enum()); bool bytes other than 0 and 1 are refused the same way.
//
// Heap-free, no exceptions, no RTTI: everything here is constexpr or inline and runs on the MCU.
#pragma once

#include <array>
#include <concepts>
#include <cstddef>
#include <cstdint>
#include <string_view>
#include <type_traits>

#include "sea/device/wire_bytes.hpp"

namespace sea::device {

// The parameter of a visit_fields overload: T or const T.
template <class M, class T>
concept RecordOf = std::same_as<std::remove_const_t<M>, T>;

// Valid range of an integer field for a text reader (lo > hi: the type's own range).
struct Range {
  int64_t lo = 1;
  int64_t hi = 0;
  constexpr bool given() const { return lo <= hi; }
};

// The bytes[0..n) of a fixed-capacity byte array whose count n is the field visited just before it.
template <class A, class N>
struct ByteRun {
  A* bytes;  // [const] std::array<uint8_t, K>
  N* n;      // [const] uint8_t
};
template <class A, class N>
constexpr ByteRun<A, N> byte_run(A& bytes, N& n) {
  return {&bytes, &n};
}

template <class T>
struct IsStdArray : std::false_type {};
template <class T, size_t N>
struct IsStdArray<std::array<T, N>> : std::true_type {};
template <class T>
concept WireArray = IsStdArray<std::remove_const_t<T>>::value;

template <class T>
concept WireEnum = std::is_enum_v<T> && sizeof(T) == 1;

template <class T>
concept WireScalar = std::same_as<T, uint8_t> || std::same_as<T, uint16_t> || std::same_as<T, uint32_t> ||
                     std::same_as<T, float> || std::same_as<T, bool> || std::same_as<T, char> || WireEnum<T>;

template <class T>
concept HasEnumMax = requires(T e) {
  { enum_max(e) } -> std::convertible_to<uint8_t>;
};

// Bytes of one scalar on the wire.
template <WireScalar T>
constexpr size_t wire_scalar_size() {
  if constexpr (std::same_as<T, uint16_t>) {
    return 2;
  } else if constexpr (std::same_as<T, uint32_t> || std::same_as<T, float>) {
    return 4;
  } else {
    return 1;
  }
}

// Counts the bytes a record takes: `fixed` always, plus each byte run (its capacity, and its current n).
struct WireSize {
  size_t fixed = 0;
  size_t run_capacity = 0;
  size_t run_now = 0;
  bool runs_fit = true;  // every run's n <= its capacity

  template <class T>
  constexpr void operator()(std::string_view, const T& f, Range = {}) {
    add(f);
  }
  template <class A, class N>
  constexpr void operator()(std::string_view, ByteRun<A, N> r, Range = {}) {
    run_capacity += r.bytes->size();
    run_now += *r.n;
    if (*r.n > r.bytes->size()) runs_fit = false;
  }

 private:
  template <class T>
  constexpr void add(const T& f) {
    if constexpr (WireScalar<T>) {
      fixed += wire_scalar_size<T>();
    } else if constexpr (WireArray<T>) {
      for (const auto& e : f) add(e);
    } else {
      visit_fields(*this, f);
    }
  }
};

// Payload bytes of M without its byte runs (kSize, or kMinSize), and with them at full capacity (kMaxSize).
template <class M>
constexpr size_t wire_min_size() {
  WireSize s;
  const M m{};
  visit_fields(s, m);
  return s.fixed;
}
template <class M>
constexpr size_t wire_max_size() {
  WireSize s;
  const M m{};
  visit_fields(s, m);
  return s.fixed + s.run_capacity;
}
template <class M>
constexpr size_t wire_fixed_size() {
  static_assert(wire_min_size<M>() == wire_max_size<M>(), "a record with a byte run has kMinSize/kMaxSize");
  return wire_min_size<M>();
}

// Number of top-level fields of a record (a nested record or an array counts once).
struct FieldCount {
  size_t n = 0;
  template <class T>
  constexpr void operator()(std::string_view, const T&, Range = {}) {
    ++n;
  }
};
template <class M>
constexpr size_t field_count() {
  FieldCount c;
  const M m{};
  visit_fields(c, m);
  return c.n;
}

// Writes every field, in order, little-endian (the caller checked the size).
class FieldWriter {
 public:
  explicit FieldWriter(WireWriter* w) : w_(w) {}

  template <class T>
  void operator()(std::string_view, const T& f, Range = {}) {
    put(f);
  }
  template <class A, class N>
  void operator()(std::string_view, ByteRun<A, N> r, Range = {}) {
    w_->bytes(r.bytes->data(), *r.n);
  }

 private:
  template <class T>
  void put(const T& f) {
    if constexpr (std::same_as<T, uint16_t>) {
      w_->u16(f);
    } else if constexpr (std::same_as<T, uint32_t>) {
      w_->u32(f);
    } else if constexpr (std::same_as<T, float>) {
      w_->f32(f);
    } else if constexpr (std::same_as<T, bool>) {
      w_->u8(f ? 1 : 0);
    } else if constexpr (WireScalar<T>) {  // uint8_t, char, one-byte enums
      w_->u8(static_cast<uint8_t>(f));
    } else if constexpr (WireArray<T>) {
      for (const auto& e : f) put(e);
    } else {
      visit_fields(*this, f);
    }
  }

  WireWriter* w_;
};

// Reads every field, in order. The caller checked the length against the record's size range; a byte
// run whose count disagrees with the bytes left sets bad_length() and stops reading.
class FieldReader {
 public:
  explicit FieldReader(WireReader* r) : r_(r) {}

  bool bad_length() const { return bad_length_; }
  bool bad_enum() const { return bad_enum_; }

  template <class T>
  void operator()(std::string_view, T& f, Range = {}) {
    if (!bad_length_) get(f);
  }
  template <class A, class N>
  void operator()(std::string_view, ByteRun<A, N> run, Range = {}) {
    if (bad_length_) return;
    if (r_->remaining() != *run.n) {
      bad_length_ = true;
      return;
    }
    r_->bytes(run.bytes->data(), *run.n);
  }

 private:
  template <class T>
  void get(T& f) {
    if constexpr (std::same_as<T, uint16_t>) {
      f = r_->u16();
    } else if constexpr (std::same_as<T, uint32_t>) {
      f = r_->u32();
    } else if constexpr (std::same_as<T, float>) {
      f = r_->f32();
    } else if constexpr (std::same_as<T, bool>) {
      const uint8_t b = r_->u8();
      if (b > 1) bad_enum_ = true;
      f = b == 1;
    } else if constexpr (WireEnum<T>) {
      const uint8_t b = r_->u8();
      if constexpr (HasEnumMax<T>) {
        if (b > enum_max(T{})) bad_enum_ = true;
      }
      f = static_cast<T>(b);
    } else if constexpr (WireScalar<T>) {  // uint8_t, char
      f = static_cast<T>(r_->u8());
    } else if constexpr (WireArray<T>) {
      for (auto& e : f) get(e);
    } else {
      visit_fields(*this, f);
    }
  }

  WireReader* r_;
  bool bad_length_ = false;
  bool bad_enum_ = false;
};

// The payload of a message (its fields only); 0 if cap is too small or a byte run's n exceeds its capacity.
template <class M>
size_t encode_fields(const M& m, uint8_t* out, size_t cap) {
  WireSize s;
  visit_fields(s, m);
  const size_t n = s.fixed + s.run_now;
  if (!s.runs_fit || cap < n) return 0;
  if (n == 0) return 0;
  WireWriter w(out, cap);
  FieldWriter fw(&w);
  visit_fields(fw, m);
  return w.size();
}

// Decodes a message payload; false if n is not a valid length for M (enum ranges are the receiver's).
template <class M>
bool decode_fields(const uint8_t* in, size_t n, M* m) {
  if (n < wire_min_size<M>() || n > wire_max_size<M>()) return false;
  if (n == 0) return true;
  WireReader r(in, n);
  FieldReader fr(&r);
  visit_fields(fr, *m);
  return !fr.bad_length();
}

}  // namespace sea::device
