#include "request_parser.hpp"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <optional>
#include <string_view>
#include <utility>

namespace waverley::server::http {
namespace {

// Room for the method, spaces and version around the target in a request line.
constexpr std::size_t kRequestLineSlack = 32;
// A chunk-size line: hex digits and extensions, which nobody needs to be long.
constexpr std::size_t kMaxChunkLine = 1024;

bool is_token_char(char c) {
  const auto u = static_cast<unsigned char>(c);
  return std::isalnum(u) || std::string_view("!#$%&'*+-.^_`|~").find(c) != std::string_view::npos;
}

bool is_token(std::string_view s) {
  return !s.empty() && std::all_of(s.begin(), s.end(), is_token_char);
}

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t')) s.remove_suffix(1);
  return s;
}

bool iequals(std::string_view a, std::string_view b) {
  return a.size() == b.size() && std::equal(a.begin(), a.end(), b.begin(), [](char x, char y) {
           return std::tolower(static_cast<unsigned char>(x)) ==
                  std::tolower(static_cast<unsigned char>(y));
         });
}

// Whether a comma-separated header value (Connection, Transfer-Encoding) lists `token`.
bool lists(std::string_view value, std::string_view token) {
  while (!value.empty()) {
    const std::size_t comma = value.find(',');
    if (iequals(trim(value.substr(0, comma)), token)) return true;
    if (comma == std::string_view::npos) break;
    value.remove_prefix(comma + 1);
  }
  return false;
}

// One line from the front of `input` without its CRLF (a bare LF is accepted too), or nothing
// when the line is not complete yet.
std::optional<std::string> take_line(std::string& input) {
  const std::size_t lf = input.find('\n');
  if (lf == std::string::npos) return std::nullopt;
  std::string line = input.substr(0, lf > 0 && input[lf - 1] == '\r' ? lf - 1 : lf);
  input.erase(0, lf + 1);
  return line;
}

std::optional<std::size_t> parse_size(std::string_view text, int base) {
  std::size_t value = 0;
  const char* end = text.data() + text.size();
  const auto [ptr, ec] = std::from_chars(text.data(), end, value, base);
  if (text.empty() || ec != std::errc() || ptr != end) return std::nullopt;
  return value;
}

}  // namespace

RequestParser::State RequestParser::fail(ErrorCode code, std::string message) {
  error_ = ParseError{code, std::move(message)};
  return state_ = State::kError;
}

RequestParser::State RequestParser::feed(std::string& input) {
  if (state_ == State::kIdle || state_ == State::kHead) parse_head(input);
  if (state_ == State::kBody) {
    if (chunked_) {
      parse_chunked_body(input);
    } else {
      parse_fixed_body(input);
    }
  }
  return state_;
}

RequestParser::State RequestParser::end_of_input() {
  if (state_ == State::kHead) return fail(ErrorCode::kParseError, "the request head ended early");
  if (state_ == State::kBody) {
    return fail(
        ErrorCode::kParseError,
        "the request body ended early, after " + std::to_string(request_.body.size()) + " bytes" +
            (chunked_ ? std::string(" (chunked)") : " of " + std::to_string(body_expected_)));
  }
  return state_;
}

RequestParser::State RequestParser::parse_head(std::string& input) {
  while (state_ == State::kIdle || state_ == State::kHead) {
    // Empty lines before a request line are allowed (RFC 9112 2.2), and are not a request yet.
    if (!request_line_done_) {
      while (input.starts_with("\r\n") || input.starts_with("\n"))
        input.erase(0, input[0] == '\r' ? 2 : 1);
      if (input.empty()) return state_;
    }
    state_ = State::kHead;
    const std::size_t before = input.size();
    std::optional<std::string> line = take_line(input);
    if (!line) {
      if (!request_line_done_ && input.size() > limits_->max_url_bytes + kRequestLineSlack) {
        return fail(ErrorCode::kUriTooLong, "the request target is longer than " +
                                                std::to_string(limits_->max_url_bytes) + " bytes");
      }
      if (head_bytes_ + input.size() > limits_->max_head_bytes) {
        return fail(ErrorCode::kHeadersTooLarge, "the request head is larger than " +
                                                     std::to_string(limits_->max_head_bytes) +
                                                     " bytes");
      }
      return state_;
    }
    head_bytes_ += before - input.size();
    if (!request_line_done_) {
      if (parse_request_line(*line) == State::kError) return state_;
    } else if (line->empty()) {
      return start_body();
    } else if (parse_header_line(*line) == State::kError) {
      return state_;
    }
    if (head_bytes_ > limits_->max_head_bytes) {
      return fail(
          ErrorCode::kHeadersTooLarge,
          "the request head is larger than " + std::to_string(limits_->max_head_bytes) + " bytes");
    }
  }
  return state_;
}

RequestParser::State RequestParser::parse_request_line(const std::string& line) {
  const std::size_t sp1 = line.find(' ');
  const std::size_t sp2 = line.rfind(' ');
  if (sp1 == std::string::npos || sp2 == sp1) {
    return fail(ErrorCode::kParseError, "malformed request line");
  }
  request_.method = line.substr(0, sp1);
  request_.target = line.substr(sp1 + 1, sp2 - sp1 - 1);
  request_.version = line.substr(sp2 + 1);
  if (request_.target.size() > limits_->max_url_bytes) {
    return fail(ErrorCode::kUriTooLong, "the request target is longer than " +
                                            std::to_string(limits_->max_url_bytes) + " bytes");
  }
  if (!is_token(request_.method) || request_.target.empty() ||
      request_.target.find(' ') != std::string::npos) {
    return fail(ErrorCode::kParseError, "malformed request line");
  }
  if (request_.version != "HTTP/1.1" && request_.version != "HTTP/1.0") {
    return fail(ErrorCode::kParseError, "unsupported HTTP version " + request_.version);
  }
  request_.keep_alive = request_.version == "HTTP/1.1";
  request_line_done_ = true;
  return state_;
}

RequestParser::State RequestParser::parse_header_line(const std::string& line) {
  if (++header_count_ > limits_->max_header_count) {
    return fail(ErrorCode::kHeadersTooLarge,
                "more than " + std::to_string(limits_->max_header_count) + " header lines");
  }
  const std::size_t colon = line.find(':');
  // No space before the colon, no folded lines (RFC 9112 5.1, 5.2): both are smuggling tools.
  if (colon == std::string::npos || !is_token(std::string_view(line).substr(0, colon))) {
    return fail(ErrorCode::kParseError, "malformed header line");
  }
  request_.headers.emplace(line.substr(0, colon),
                           std::string(trim(std::string_view(line).substr(colon + 1))));
  return state_;
}

RequestParser::State RequestParser::start_body() {
  const httplib::Headers& h = request_.headers;
  if (const auto c = h.find("Connection"); c != h.end()) {
    if (lists(c->second, "close")) request_.keep_alive = false;
    if (lists(c->second, "keep-alive")) request_.keep_alive = true;
  }
  const auto te = h.find("Transfer-Encoding");
  const auto [cl_first, cl_last] = h.equal_range("Content-Length");
  if (te != h.end()) {
    // Both framings at once is how requests are smuggled past proxies (RFC 9112 6.3).
    if (cl_first != cl_last) {
      return fail(ErrorCode::kParseError, "both Transfer-Encoding and Content-Length");
    }
    if (!iequals(trim(te->second), "chunked") || h.count("Transfer-Encoding") > 1) {
      return fail(ErrorCode::kUnsupported, "Transfer-Encoding " + te->second +
                                               " is not supported; send chunked or a "
                                               "Content-Length");
    }
    chunked_ = true;
  } else {
    for (auto it = cl_first; it != cl_last; ++it) {
      const auto n = parse_size(it->second, 10);
      if (!n || (it != cl_first && *n != body_expected_)) {
        return fail(ErrorCode::kParseError, "bad Content-Length " + it->second);
      }
      body_expected_ = *n;
    }
    if (body_expected_ > limits_->max_body_bytes) {
      return fail(ErrorCode::kTooLarge, "request body too large (" +
                                            std::to_string(body_expected_) + " bytes; at most " +
                                            std::to_string(limits_->max_body_bytes) + ")");
    }
  }
  if (const auto e = h.find("Expect"); e != h.end()) {
    if (!iequals(trim(e->second), "100-continue")) {
      return fail(ErrorCode::kUnsupported, "Expect " + e->second + " is not supported");
    }
    expect_continue_ = true;
  }
  state_ = State::kBody;
  if (!chunked_ && body_expected_ == 0) state_ = State::kComplete;
  return state_;
}

RequestParser::State RequestParser::parse_fixed_body(std::string& input) {
  const std::size_t n = std::min(input.size(), body_expected_ - request_.body.size());
  request_.body.append(input, 0, n);
  input.erase(0, n);
  if (request_.body.size() == body_expected_) state_ = State::kComplete;
  return state_;
}

RequestParser::State RequestParser::parse_chunked_body(std::string& input) {
  while (state_ == State::kBody) {
    if (chunk_ == Chunk::kData) {
      const std::size_t n = std::min(input.size(), chunk_left_);
      if (n == 0) return state_;
      request_.body.append(input, 0, n);
      input.erase(0, n);
      chunk_left_ -= n;
      if (chunk_left_ == 0) chunk_ = Chunk::kDataEnd;
      continue;
    }
    const std::size_t before = input.size();
    std::optional<std::string> line = take_line(input);
    if (!line) {
      const bool too_long = chunk_ == Chunk::kTrailer
                                ? head_bytes_ + input.size() > limits_->max_head_bytes
                                : input.size() > kMaxChunkLine;
      if (too_long) return fail(ErrorCode::kParseError, "malformed chunked body");
      return state_;
    }
    switch (chunk_) {
      case Chunk::kSize: {
        const std::string_view size_text = trim(std::string_view(*line).substr(0, line->find(';')));
        const auto size = parse_size(size_text, 16);
        if (!size) return fail(ErrorCode::kParseError, "malformed chunk size " + *line);
        if (*size > limits_->max_body_bytes - request_.body.size()) {
          return fail(ErrorCode::kTooLarge, "request body too large (chunked; at most " +
                                                std::to_string(limits_->max_body_bytes) +
                                                " bytes)");
        }
        body_expected_ = request_.body.size() + *size;
        chunk_left_ = *size;
        chunk_ = *size == 0 ? Chunk::kTrailer : Chunk::kData;
        break;
      }
      case Chunk::kDataEnd:
        if (!line->empty()) return fail(ErrorCode::kParseError, "malformed chunked body");
        chunk_ = Chunk::kSize;
        break;
      case Chunk::kTrailer:
        // Trailers are read and dropped: nothing here needs them; they count into the head.
        head_bytes_ += before - input.size();
        if (head_bytes_ > limits_->max_head_bytes) {
          return fail(ErrorCode::kHeadersTooLarge, "the request trailers are too large");
        }
        if (line->empty()) state_ = State::kComplete;
        break;
      case Chunk::kData:
        break;
    }
  }
  return state_;
}

ParsedRequest RequestParser::take() {
  ParsedRequest out = std::move(request_);
  *this = RequestParser(*limits_);
  return out;
}

}  // namespace waverley::server::http
