// read_json_file: the one place files become JSON, so that every file error looks the same.
#include "waverley/protocol/error.hpp"
#include "waverley/protocol/json_reader.hpp"
#include "waverley/protocol/mission_io.hpp"

#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>
#include <optional>
#include <set>
#include <string>
#include <vector>

namespace waverley::protocol {
namespace {

// JSON allows repeated keys and nlohmann keeps the last one, so {"reward": 1, "reward": 9}
// would silently mean 9. This parser callback tracks where it is (as a JSON pointer) and
// rejects a key seen twice in one object.
class DuplicateKeyCheck {
 public:
  explicit DuplicateKeyCheck(int max_depth) : max_depth_(max_depth) {}

  bool operator()(int depth, nlohmann::json::parse_event_t event, nlohmann::json& parsed) {
    using Event = nlohmann::json::parse_event_t;
    switch (event) {
      case Event::object_start:
      case Event::array_start:
        begin_value();
        // `depth` counts the containers around this one. Stops at the first level too deep,
        // before the document is built: deep nesting costs recursion later (serialisation,
        // destruction) that a hostile body must not trigger.
        if (depth + 1 > max_depth_) throw TooDeep{pointer()};
        frames_.push_back({event == Event::array_start, 0, {}, {}});
        break;
      case Event::object_end:
      case Event::array_end:
        frames_.pop_back();
        break;
      case Event::key: {
        Frame& f = frames_.back();
        f.key = parsed.get<std::string>();
        if (!f.keys.insert(f.key).second) duplicate_ = pointer();
        break;
      }
      case Event::value:
        begin_value();
        break;
    }
    return true;
  }

  // The pointer of the first repeated key, if any.
  const std::optional<std::string>& duplicate() const { return duplicate_; }

  struct TooDeep {
    std::string pointer;
  };

 private:
  struct Frame {
    bool array;
    std::size_t next_index;
    std::string key;
    std::set<std::string> keys;
  };

  void begin_value() {
    if (!frames_.empty() && frames_.back().array) ++frames_.back().next_index;
  }

  std::string pointer() const {
    std::string out;
    for (const auto& f : frames_) {
      out = f.array ? json_pointer_append(out, f.next_index - 1) : json_pointer_append(out, f.key);
    }
    return out;
  }

  int max_depth_;
  std::vector<Frame> frames_;
  std::optional<std::string> duplicate_;
};

// what() is "[json.exception.parse_error.101] parse error at line L, column C: ..."; the
// bracketed id means nothing to a user, the line and column do.
std::string parse_error_detail(const nlohmann::json::exception& e) {
  std::string detail = e.what();
  if (const auto close = detail.find("] ");
      detail.starts_with("[json.") && close != std::string::npos) {
    detail.erase(0, close + 2);
  }
  return detail;
}

}  // namespace

nlohmann::json parse_json_text(std::string_view text, const std::string& source, int max_depth) {
  DuplicateKeyCheck check(max_depth);
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(text.begin(), text.end(), std::ref(check));
  } catch (const nlohmann::json::parse_error& e) {
    throw Error(ErrorCode::kParseError, source + " is not valid JSON: " + parse_error_detail(e));
  } catch (const nlohmann::json::out_of_range& e) {
    // A number beyond double's range (1e999): valid JSON grammar, but no value can hold it.
    throw Error(ErrorCode::kParseError, source + ": " + parse_error_detail(e));
  } catch (const DuplicateKeyCheck::TooDeep& e) {
    throw Error(ErrorCode::kParseError,
                source + " nests deeper than " + std::to_string(max_depth) + " levels", e.pointer);
  }
  if (check.duplicate()) {
    throw Error(ErrorCode::kParseError,
                source + ": key given twice in one object (only the last would count)",
                *check.duplicate());
  }
  return j;
}

nlohmann::json read_json_file(const std::string& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) {
    throw Error(ErrorCode::kNotFound, "\"" + path + "\" is a directory, not a JSON file");
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(ErrorCode::kNotFound, "cannot open \"" + path + "\"");
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  return parse_json_text(text, "\"" + path + "\"");
}

}  // namespace waverley::protocol
