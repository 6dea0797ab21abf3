#include "array_counts.hpp"

#include <nlohmann/json.hpp>

namespace waverley::server {
namespace {

using Json = nlohmann::json;

// Counts the elements of the watched arrays and stops the parse (returns false) at the first
// array over its limit. nlohmann's SAX parser keeps its own stack, so depth costs no recursion.
class ArrayCounter : public nlohmann::json_sax<Json> {
 public:
  explicit ArrayCounter(const std::vector<ArrayLimit>& limits) : limits_(limits) {}

  const std::optional<std::string>& over() const { return over_; }

  bool null() override { return element(); }
  bool boolean(bool) override { return element(); }
  bool number_integer(number_integer_t) override { return element(); }
  bool number_unsigned(number_unsigned_t) override { return element(); }
  bool number_float(number_float_t, const string_t&) override { return element(); }
  bool string(string_t&) override { return element(); }
  bool binary(binary_t&) override { return element(); }
  bool start_object(std::size_t) override {
    const bool go_on = element();
    ++depth_;
    return go_on;
  }
  bool end_object() override {
    --depth_;
    return true;
  }
  bool key(string_t& k) override {
    if (depth_ == 1) key_ = k;
    return true;
  }
  bool start_array(std::size_t) override {
    const bool go_on = element();
    if (depth_ == 1) {
      watched_ = nullptr;
      for (const ArrayLimit& l : limits_) {
        if (l.key == key_) watched_ = &l;
      }
      count_ = 0;
    }
    ++depth_;
    return go_on;
  }
  bool end_array() override {
    --depth_;
    if (depth_ == 1) watched_ = nullptr;
    return true;
  }
  bool parse_error(std::size_t, const std::string&, const nlohmann::detail::exception&) override {
    return false;
  }

 private:
  // Called as each value begins; counts it when it is an element of a watched array.
  bool element() {
    if (watched_ == nullptr || depth_ != 2) return true;
    if (++count_ <= watched_->limit) return true;
    over_ = watched_->key;
    return false;
  }

  const std::vector<ArrayLimit>& limits_;
  int depth_ = 0;
  std::string key_;
  const ArrayLimit* watched_ = nullptr;
  std::size_t count_ = 0;
  std::optional<std::string> over_;
};

}  // namespace

std::optional<std::string> first_array_over_limit(std::string_view text,
                                                  const std::vector<ArrayLimit>& limits) {
  ArrayCounter counter(limits);
  Json::sax_parse(text.begin(), text.end(), &counter, nlohmann::json::input_format_t::json,
                  /*strict=*/true);
  return counter.over();
}

}  // namespace waverley::server
