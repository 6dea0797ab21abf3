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
  bool operator()(int /*depth*/, nlohmann::json::parse_event_t event, nlohmann::json& parsed) {
    using Event = nlohmann::json::parse_event_t;
    switch (event) {
      case Event::object_start:
        begin_value();
        frames_.push_back({false, 0, {}, {}});
        break;
      case Event::array_start:
        begin_value();
        frames_.push_back({true, 0, {}, {}});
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

  std::vector<Frame> frames_;
  std::optional<std::string> duplicate_;
};

}  // namespace

nlohmann::json read_json_file(const std::string& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) {
    throw Error(ErrorCode::kNotFound, "\"" + path + "\" is a directory, not a JSON file");
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(ErrorCode::kNotFound, "cannot open \"" + path + "\"");
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  DuplicateKeyCheck check;
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(text, std::ref(check));
  } catch (const nlohmann::json::parse_error& e) {
    // what() is "[json.exception.parse_error.101] parse error at line L, column C: ..."; the
    // bracketed id means nothing to a user, the line and column do.
    std::string detail = e.what();
    if (const auto close = detail.find("] ");
        detail.starts_with("[json.") && close != std::string::npos) {
      detail.erase(0, close + 2);
    }
    throw Error(ErrorCode::kParseError, "\"" + path + "\" is not valid JSON: " + detail);
  }
  if (check.duplicate()) {
    throw Error(ErrorCode::kParseError,
                "\"" + path + "\": key given twice in one object (only the last would count)",
                *check.duplicate());
  }
  return j;
}

}  // namespace waverley::protocol
