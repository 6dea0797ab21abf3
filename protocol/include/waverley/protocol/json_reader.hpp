// Reading JSON with validation: every value carries its JSON pointer (RFC 6901) so that each
// error names the exact field, e.g. "/tasks/3/position/lat: expected a number in [-90, 90]".
// ObjectReader records which keys were read, so that finish() rejects unknown keys (a typo such
// as "rewrad" must not pass silently).
#pragma once

#include "waverley/core/enum_names.hpp"

#include <nlohmann/json.hpp>

#include <cstddef>
#include <cstdint>
#include <initializer_list>
#include <limits>
#include <optional>
#include <set>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace waverley::protocol {

// "/a/b" + "c~d" -> "/a/b/c~0d" (RFC 6901 escaping).
std::string json_pointer_append(const std::string& path, std::string_view token);
std::string json_pointer_append(const std::string& path, std::size_t index);

// An interval of allowed numbers, which also says itself in error messages.
class Bound {
 public:
  static Bound any() { return {}; }
  static Bound positive() { return {0.0, kInf, true, false, "a positive number"}; }
  static Bound non_negative() { return {0.0, kInf, false, false, "a number >= 0"}; }
  static Bound non_positive() { return {-kInf, 0.0, false, false, "a number <= 0"}; }
  static Bound at_least(double lo);
  static Bound at_most(double hi);
  static Bound closed(double lo, double hi);       // [lo, hi]
  static Bound open(double lo, double hi);         // (lo, hi)
  static Bound closed_open(double lo, double hi);  // [lo, hi)
  static Bound open_closed(double lo, double hi);  // (lo, hi]

  bool contains(double x) const;
  const std::string& description() const { return description_; }

 private:
  static constexpr double kInf = std::numeric_limits<double>::infinity();
  Bound() = default;
  Bound(double lo, double hi, bool lo_open, bool hi_open, std::string description)
      : lo_(lo),
        hi_(hi),
        lo_open_(lo_open),
        hi_open_(hi_open),
        description_(std::move(description)) {}
  double lo_ = -kInf, hi_ = kInf;
  bool lo_open_ = false, hi_open_ = false;
  std::string description_ = "a finite number";
};

class ObjectReader;

// One JSON value and its pointer. Accessors throw waverley::Error(kInvalidField) naming path().
class JsonReader {
 public:
  JsonReader(const nlohmann::json& j, std::string path) : j_(&j), path_(std::move(path)) {}

  const nlohmann::json& json() const { return *j_; }
  const std::string& path() const { return path_; }

  double number(const Bound& bound = Bound::any()) const;
  std::int64_t integer(std::int64_t lo, std::int64_t hi) const;
  std::uint64_t unsigned_integer() const;
  bool boolean() const;
  std::string string() const;
  std::string non_empty_string() const;
  // One of the given names; "expected one of "a", "b"" otherwise.
  template <typename E>
  E choice(std::initializer_list<std::pair<std::string_view, E>> options) const;
  // A value named in E's table (core/enum_names.hpp), in the table's order in the error.
  template <typename E>
  E named() const;

  // Arrays: size() throws unless the value is an array.
  std::size_t array_size() const;
  JsonReader element(std::size_t i) const;
  std::vector<JsonReader> elements() const;
  std::vector<double> numbers(const Bound& bound = Bound::any()) const;

  ObjectReader object() const;

  [[noreturn]] void fail(const std::string& message) const;

 private:
  const nlohmann::json* j_;
  std::string path_;
};

// A JSON object being read field by field.
class ObjectReader {
 public:
  explicit ObjectReader(const JsonReader& value);

  const std::string& path() const { return path_; }
  std::string field_path(std::string_view key) const { return json_pointer_append(path_, key); }
  bool has(std::string_view key) const;

  JsonReader required(std::string_view key);
  std::optional<JsonReader> optional(std::string_view key);
  void ignore(std::string_view key) { used_.emplace(key); }

  double number(std::string_view key, const Bound& bound = Bound::any()) {
    return required(key).number(bound);
  }
  double number_or(std::string_view key, double fallback, const Bound& bound = Bound::any());
  std::string string(std::string_view key) { return required(key).string(); }

  // At most one of the two keys may be present (error names the second).
  void exclusive(std::string_view a, std::string_view b) const;

  // Rejects any key that was not read, suggesting the closest known key.
  void finish() const;

 private:
  const nlohmann::json* j_;
  std::string path_;
  std::set<std::string, std::less<>> used_;
};

template <typename E>
E JsonReader::choice(std::initializer_list<std::pair<std::string_view, E>> options) const {
  if (j_->is_string()) {
    const auto& s = j_->get_ref<const std::string&>();
    for (const auto& [name, value] : options) {
      if (s == name) return value;
    }
  }
  std::vector<std::string_view> names;
  for (const auto& option : options) names.push_back(option.first);
  std::string message = "expected one of ";
  for (std::size_t i = 0; i < names.size(); ++i) {
    message += (i ? ", \"" : "\"") + std::string(names[i]) + "\"";
  }
  fail(message);
}

template <typename E>
E JsonReader::named() const {
  if (j_->is_string()) {
    if (const auto value = core::parse<E>(j_->get_ref<const std::string&>())) return *value;
  }
  fail("expected one of " + core::quoted_names<E>());
}

}  // namespace waverley::protocol
