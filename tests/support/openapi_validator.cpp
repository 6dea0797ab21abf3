// The OpenAPI answer validator's implementation (openapi_validator.hpp), compiled once: valijson's
// templates take about 25 s to compile, which every test file that starts a test server would
// otherwise pay again.
#include "openapi_validator.hpp"

#include <valijson/adapters/nlohmann_json_adapter.hpp>
#include <valijson/schema.hpp>
#include <valijson/schema_parser.hpp>
#include <valijson/validation_results.hpp>
#include <valijson/validator.hpp>

#include <algorithm>
#include <cctype>
#include <map>
#include <mutex>
#include <optional>
#include <regex>

namespace waverley::server::testing {

struct OpenApiValidator::Impl {
  // Fetches GET /openapi.json from the server on `port` unless a document is already loaded.
  // Test servers call it right after they start (before any test could drain them).
  void load(int port) {
    std::lock_guard lock(mutex_);
    if (doc_) return;
    httplib::Client cli("127.0.0.1", port);
    cli.set_read_timeout(30, 0);
    const auto r = cli.Get("/openapi.json");
    if (!r || r->status != 200) {
      ADD_FAILURE() << "cannot fetch /openapi.json from port " << port;
      return;
    }
    doc_ = nlohmann::json::parse(r->body);
    for (const auto& [pattern, item] : (*doc_)["paths"].items()) {
      patterns_.push_back({pattern, std::regex(pattern_regex(pattern))});
    }
  }

  // Empty when the answer matches the document; else what does not. `path` may carry a query.
  std::string check(const std::string& method, const std::string& path, int status,
                    const std::string& content_type, const std::string& body) {
    std::lock_guard lock(mutex_);
    if (!doc_) return "no OpenAPI document loaded";
    const std::string raw_path = path.substr(0, path.find('?'));
    const std::string where = method + ' ' + raw_path + ' ' + std::to_string(status) + ' ' +
                              (content_type.empty() ? "(no content type)" : content_type);
    const std::string media = media_type(content_type);
    const auto pattern = route_of(raw_path);
    // Paths no route serves and OPTIONS (answered for every path, not an operation of its own)
    // can only give the one error shape, or no body at all.
    std::string lower_method = method;
    for (char& c : lower_method) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    if (!pattern || lower_method == "options" ||
        !(*doc_)["paths"][*pattern].contains(lower_method)) {
      if (body.empty() && status < 300) return {};  // OPTIONS' 204
      // A 2xx elsewhere: a file of the operator page (--web), not part of the API.
      if (status < 400) return pattern ? where + ": not an operation of the document" : "";
      return validate("#/components/schemas/Error", body, media, where);
    }
    const nlohmann::json& responses = (*doc_)["paths"][*pattern][lower_method]["responses"];
    const std::string code = std::to_string(status);
    if (!responses.contains(code)) return where + ": status not documented for " + *pattern;
    nlohmann::json response = responses[code];
    std::string at = "#/paths/" + escape(*pattern) + '/' + lower_method + "/responses/" + code;
    if (response.contains("$ref")) {
      at = response["$ref"];
      response = resolve(at);
    }
    if (!response.contains("content")) {
      return body.empty() ? std::string{} : where + ": a body where the document has none";
    }
    for (const auto& [type, content] : response["content"].items()) {
      if (media_type(type) != media) continue;
      return validate(at + "/content/" + escape(type) + "/schema", body, media, where,
                      content["schema"]);
    }
    return where + ": content type not documented for " + *pattern;
  }

  struct Pattern {
    std::string path;
    std::regex regex;
  };

  static std::string media_type(const std::string& content_type) {
    std::string m = content_type.substr(0, content_type.find(';'));
    while (!m.empty() && m.back() == ' ') m.pop_back();
    return m;
  }
  static bool is_json(const std::string& media) {
    return media == "application/json" ||
           (media.size() > 5 && media.compare(media.size() - 5, 5, "+json") == 0);
  }
  // "/v1/missions/{id}/plan.geojson" -> "/v1/missions/[^/]+/plan\.geojson"
  static std::string pattern_regex(const std::string& pattern) {
    std::string out;
    for (std::size_t i = 0; i < pattern.size(); ++i) {
      if (pattern[i] == '{') {
        i = pattern.find('}', i);
        out += "[^/]+";
      } else {
        if (std::string_view(".^$|()[]*+?\\").find(pattern[i]) != std::string_view::npos)
          out += '\\';
        out += pattern[i];
      }
    }
    return out;
  }
  // JSON pointer escaping of one reference token (RFC 6901).
  static std::string escape(const std::string& token) {
    std::string out;
    for (char c : token) out += c == '~' ? "~0" : c == '/' ? "~1" : std::string(1, c);
    return out;
  }

  // The documented path `raw` falls under; literal paths win over templated ones.
  std::optional<std::string> route_of(const std::string& raw) const {
    std::optional<std::string> best;
    std::size_t best_params = 0;
    for (const auto& p : patterns_) {
      if (!std::regex_match(raw, p.regex)) continue;
      const auto params = static_cast<std::size_t>(std::count(p.path.begin(), p.path.end(), '{'));
      if (!best || params < best_params) best = p.path, best_params = params;
    }
    return best;
  }
  nlohmann::json resolve(const std::string& ref) const {
    return (*doc_).at(nlohmann::json::json_pointer(ref.substr(1)));
  }

  // Validates `body` against the schema at `pointer` of the document (given, or looked up),
  // with the whole document's components in reach of its $refs.
  std::string validate(const std::string& pointer, const std::string& body,
                       const std::string& media, const std::string& where,
                       std::optional<nlohmann::json> given = std::nullopt) {
    if (!is_json(media)) {
      return media.empty() && !body.empty() ? where + ": a body without a content type"
                                            : std::string{};
    }
    auto& schema = schemas_[pointer];
    if (!schema) {
      nlohmann::json root = given ? *given : resolve(pointer);
      root["components"] = (*doc_)["components"];  // an unknown keyword to the validator
      schema = std::make_unique<valijson::Schema>();
      valijson::SchemaParser parser(valijson::SchemaParser::kDraft7);
      valijson::adapters::NlohmannJsonAdapter adapter(root);
      parser.populateSchema(adapter, *schema);
    }
    const auto parsed = nlohmann::json::parse(body, nullptr, false);
    if (parsed.is_discarded()) return where + ": the body is not JSON: " + body.substr(0, 200);
    valijson::Validator validator;
    valijson::ValidationResults results;
    valijson::adapters::NlohmannJsonAdapter target(parsed);
    if (validator.validate(*schema, target, &results)) return {};
    std::string errors = where + " does not match " + pointer + ':';
    valijson::ValidationResults::Error e;
    for (int n = 0; n < 8 && results.popError(e); ++n) {
      std::string at;
      for (const auto& c : e.context) at += c;
      errors += "\n  " + at + ": " + e.description;
    }
    return errors + "\n  body: " + body.substr(0, 400);
  }

  std::mutex mutex_;
  std::optional<nlohmann::json> doc_;
  std::vector<Pattern> patterns_;
  std::map<std::string, std::unique_ptr<valijson::Schema>> schemas_;
};

OpenApiValidator::OpenApiValidator() : impl_(std::make_unique<Impl>()) {}
OpenApiValidator::~OpenApiValidator() = default;

OpenApiValidator& OpenApiValidator::instance() {
  static OpenApiValidator validator;
  return validator;
}

void OpenApiValidator::load(int port) { impl_->load(port); }

std::string OpenApiValidator::check(const std::string& method, const std::string& path, int status,
                                    const std::string& content_type, const std::string& body) {
  return impl_->check(method, path, status, content_type, body);
}

}  // namespace waverley::server::testing
