// An incremental HTTP/1.1 request parser: bytes in as they arrive, one complete request out, or
// the error to answer with. It holds the limits on URL, head and body (chunked bodies decoded
// and counted), so that nothing past a limit is ever buffered. It does no I/O and keeps no
// clock: the connection loop owns sockets and deadlines.
#pragma once

#include "waverley/protocol/error.hpp"
#include "waverley/server/http_limits.hpp"

#include <httplib.h>

#include <cstddef>
#include <optional>
#include <string>

namespace waverley::server::http {

struct ParsedRequest {
  std::string method;
  std::string target;   // as sent: path and query
  std::string version;  // "HTTP/1.1" or "HTTP/1.0"
  httplib::Headers headers;
  std::string body;
  bool keep_alive = true;
};

struct ParseError {
  ErrorCode code;
  std::string message;
};

class RequestParser {
 public:
  enum class State {
    kIdle,      // nothing of a request yet
    kHead,      // part of the request line or headers
    kBody,      // head complete, body pending
    kComplete,  // take() the request
    kError,     // error() says what to answer; the connection is then closed
  };

  explicit RequestParser(const HttpLimits& limits) : limits_(&limits) {}

  // Consumes what it can from the front of `input` (bytes after a complete request stay there:
  // the next request of a pipelining client). Returns the new state.
  State feed(std::string& input);
  // The client closed its side: a request in progress becomes an error.
  State end_of_input();

  State state() const { return state_; }
  // Body bytes announced or decoded so far (for the server's body budget).
  std::size_t body_bytes_expected() const { return body_expected_; }
  // The head asked for "Expect: 100-continue" and the body has not started.
  bool wants_continue() const { return expect_continue_ && state_ == State::kBody; }
  const ParsedRequest& head() const { return request_; }
  const ParseError& error() const { return *error_; }

  // The complete request; the parser starts over for the next one.
  ParsedRequest take();

 private:
  State fail(ErrorCode code, std::string message);
  State parse_head(std::string& input);
  State parse_request_line(const std::string& line);
  State parse_header_line(const std::string& line);
  State start_body();
  State parse_fixed_body(std::string& input);
  State parse_chunked_body(std::string& input);

  const HttpLimits* limits_;
  State state_ = State::kIdle;
  ParsedRequest request_;
  std::optional<ParseError> error_;
  std::size_t head_bytes_ = 0;
  std::size_t header_count_ = 0;
  bool request_line_done_ = false;
  bool expect_continue_ = false;
  bool chunked_ = false;
  std::size_t body_expected_ = 0;  // Content-Length, or decoded chunk bytes so far plus pending
  std::size_t chunk_left_ = 0;     // chunked: data bytes left in the current chunk
  enum class Chunk { kSize, kData, kDataEnd, kTrailer } chunk_ = Chunk::kSize;
};

}  // namespace waverley::server::http
