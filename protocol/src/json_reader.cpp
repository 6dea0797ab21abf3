// JsonReader / ObjectReader: typed access to JSON values with pointer-named errors.
#include "waverley/protocol/json_reader.hpp"

#include "waverley/protocol/error.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

namespace waverley::protocol {
namespace {

std::string format_number(double x) {
  std::ostringstream out;
  out << x;
  return out.str();
}

const char* type_name(const nlohmann::json& j) { return j.type_name(); }

// Levenshtein distance, for "did you mean" suggestions on unknown keys.
std::size_t edit_distance(std::string_view a, std::string_view b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diagonal = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diagonal = up;
    }
  }
  return row[b.size()];
}

}  // namespace

std::string json_pointer_append(const std::string& path, std::string_view token) {
  std::string out = path;
  out += '/';
  for (char c : token) {
    if (c == '~') {
      out += "~0";
    } else if (c == '/') {
      out += "~1";
    } else {
      out += c;
    }
  }
  return out;
}

std::string json_pointer_append(const std::string& path, std::size_t index) {
  return path + "/" + std::to_string(index);
}

Bound Bound::at_least(double lo) {
  return {lo, kInf, false, false, "a number >= " + format_number(lo)};
}
Bound Bound::at_most(double hi) {
  return {-kInf, hi, false, false, "a number <= " + format_number(hi)};
}
Bound Bound::closed(double lo, double hi) {
  return {lo, hi, false, false,
          "a number in [" + format_number(lo) + ", " + format_number(hi) + "]"};
}
Bound Bound::open(double lo, double hi) {
  return {lo, hi, true, true, "a number in (" + format_number(lo) + ", " + format_number(hi) + ")"};
}
Bound Bound::closed_open(double lo, double hi) {
  return {lo, hi, false, true,
          "a number in [" + format_number(lo) + ", " + format_number(hi) + ")"};
}
Bound Bound::open_closed(double lo, double hi) {
  return {lo, hi, true, false,
          "a number in (" + format_number(lo) + ", " + format_number(hi) + "]"};
}

bool Bound::contains(double x) const {
  if (!std::isfinite(x)) return false;
  if (lo_open_ ? !(x > lo_) : !(x >= lo_)) return false;
  if (hi_open_ ? !(x < hi_) : !(x <= hi_)) return false;
  return true;
}

void JsonReader::fail(const std::string& message) const { throw_invalid(path_, message); }

double JsonReader::number(const Bound& bound) const {
  // NaN/Infinity cannot come from JSON text, but can from a json built in code: guard anyway.
  if (!j_->is_number() || !bound.contains(j_->get<double>())) {
    fail("expected " + bound.description());
  }
  return j_->get<double>();
}

std::int64_t JsonReader::integer(std::int64_t lo, std::int64_t hi) const {
  const std::string expected =
      "expected an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]";
  // nlohmann stores every non-negative integer literal as unsigned: range-check it both ways.
  if (j_->is_number_unsigned()) {
    const auto u = j_->get<std::uint64_t>();
    if (u > static_cast<std::uint64_t>(std::numeric_limits<std::int64_t>::max())) fail(expected);
    const auto i = static_cast<std::int64_t>(u);
    if (i < lo || i > hi) fail(expected);
    return i;
  }
  if (j_->is_number_integer()) {
    const auto i = j_->get<std::int64_t>();
    if (i < lo || i > hi) fail(expected);
    return i;
  }
  // Accept 3.0 for 3 (some writers emit every number as a float), nothing fractional.
  if (j_->is_number_float()) {
    const double d = j_->get<double>();
    if (std::isfinite(d) && d == std::floor(d) && d >= static_cast<double>(lo) &&
        d <= static_cast<double>(hi)) {
      return static_cast<std::int64_t>(d);
    }
  }
  fail(expected);
}

std::uint64_t JsonReader::unsigned_integer() const {
  if (j_->is_number_unsigned()) return j_->get<std::uint64_t>();
  if (j_->is_number_integer() && j_->get<std::int64_t>() >= 0) {
    return static_cast<std::uint64_t>(j_->get<std::int64_t>());
  }
  fail("expected an integer >= 0");
}

bool JsonReader::boolean() const {
  if (!j_->is_boolean()) fail("expected true or false");
  return j_->get<bool>();
}

std::string JsonReader::string() const {
  if (!j_->is_string()) fail(std::string("expected a string, got ") + type_name(*j_));
  return j_->get<std::string>();
}

std::string JsonReader::non_empty_string() const {
  std::string s = string();
  if (s.empty()) fail("expected a non-empty string");
  return s;
}

std::size_t JsonReader::array_size() const {
  if (!j_->is_array()) fail(std::string("expected an array, got ") + type_name(*j_));
  return j_->size();
}

JsonReader JsonReader::element(std::size_t i) const {
  array_size();
  return JsonReader((*j_)[i], json_pointer_append(path_, i));
}

std::vector<JsonReader> JsonReader::elements() const {
  std::vector<JsonReader> out;
  const std::size_t n = array_size();
  out.reserve(n);
  for (std::size_t i = 0; i < n; ++i) out.push_back(element(i));
  return out;
}

std::vector<double> JsonReader::numbers(const Bound& bound) const {
  std::vector<double> out;
  for (const auto& e : elements()) out.push_back(e.number(bound));
  return out;
}

ObjectReader JsonReader::object() const { return ObjectReader(*this); }

ObjectReader::ObjectReader(const JsonReader& value) : j_(&value.json()), path_(value.path()) {
  if (!j_->is_object()) value.fail(std::string("expected an object, got ") + type_name(*j_));
}

bool ObjectReader::has(std::string_view key) const { return j_->contains(key); }

JsonReader ObjectReader::required(std::string_view key) {
  auto value = optional(key);
  if (!value) {
    // A misspelt required key shows up as "missing": point at the likely culprit.
    std::string message = "missing required field";
    for (const auto& item : j_->items()) {
      if (used_.count(item.key())) continue;
      if (edit_distance(item.key(), key) <= std::max<std::size_t>(1, key.size() / 3)) {
        message += " (is \"" + item.key() + "\" a misspelling?)";
        break;
      }
    }
    throw Error(ErrorCode::kMissingField, message, field_path(key));
  }
  return *value;
}

std::optional<JsonReader> ObjectReader::optional(std::string_view key) {
  used_.emplace(key);
  const auto it = j_->find(key);
  if (it == j_->end()) return std::nullopt;
  return JsonReader(*it, field_path(key));
}

double ObjectReader::number_or(std::string_view key, double fallback, const Bound& bound) {
  const auto value = optional(key);
  return value ? value->number(bound) : fallback;
}

void ObjectReader::exclusive(std::string_view a, std::string_view b) const {
  if (has(a) && has(b)) {
    throw_invalid(field_path(b), "\"" + std::string(a) + "\" and \"" + std::string(b) +
                                     "\" are mutually exclusive: give one");
  }
}

void ObjectReader::finish() const {
  for (const auto& [key, value] : j_->items()) {
    if (used_.count(key)) continue;
    std::string message = "unknown field \"" + key + "\"";
    const std::string* best = nullptr;
    std::size_t best_distance = 0;
    for (const auto& known : used_) {
      const std::size_t d = edit_distance(key, known);
      if (!best || d < best_distance) {
        best = &known;
        best_distance = d;
      }
    }
    if (best && best_distance <= std::max<std::size_t>(2, key.size() / 3)) {
      message += " (did you mean \"" + *best + "\"?)";
    }
    throw_invalid(field_path(key), message);
  }
}

}  // namespace waverley::protocol
