#include "response_writer.hpp"

#include <cstdio>

namespace waverley::server::http {
namespace {

const char* reason_phrase(int status) {
  switch (status) {
    case 100:
      return "Continue";
    case 200:
      return "OK";
    case 201:
      return "Created";
    case 202:
      return "Accepted";
    case 204:
      return "No Content";
    case 304:
      return "Not Modified";
    case 400:
      return "Bad Request";
    case 401:
      return "Unauthorized";
    case 403:
      return "Forbidden";
    case 404:
      return "Not Found";
    case 405:
      return "Method Not Allowed";
    case 408:
      return "Request Timeout";
    case 409:
      return "Conflict";
    case 413:
      return "Content Too Large";
    case 414:
      return "URI Too Long";
    case 415:
      return "Unsupported Media Type";
    case 422:
      return "Unprocessable Content";
    case 429:
      return "Too Many Requests";
    case 431:
      return "Request Header Fields Too Large";
    case 500:
      return "Internal Server Error";
    case 501:
      return "Not Implemented";
    case 503:
      return "Service Unavailable";
    default:
      return "";
  }
}

bool streamed(const httplib::Response& res) {
  return res.content_provider_ && res.is_chunked_content_provider_;
}

}  // namespace

std::string response_head(httplib::Response& res, bool keep_alive) {
  if (res.status < 100) res.status = 500;
  if ((res.status == 503 || res.status == 429) && !res.has_header("Retry-After")) {
    res.set_header("Retry-After", kDefaultRetryAfterS);
  }
  std::string out =
      "HTTP/1.1 " + std::to_string(res.status) + ' ' + reason_phrase(res.status) + "\r\n";
  for (const auto& [name, value] : res.headers) {
    if (name == "Content-Length" || name == "Connection" || name == "Transfer-Encoding") continue;
    out += name + ": " + value + "\r\n";
  }
  if (streamed(res)) {
    out += "Transfer-Encoding: chunked\r\n";
  } else if (res.status != 204 && res.status != 304) {
    out += "Content-Length: " + std::to_string(res.body.size()) + "\r\n";
  }
  out += keep_alive ? "Connection: keep-alive\r\n\r\n" : "Connection: close\r\n\r\n";
  return out;
}

std::string response_bytes(httplib::Response& res, bool keep_alive, bool head_only) {
  std::string out = response_head(res, keep_alive);
  if (!head_only && res.status != 204 && res.status != 304) out += res.body;
  return out;
}

std::string chunk_bytes(std::string_view data) {
  char size[20];
  std::snprintf(size, sizeof size, "%zx\r\n", data.size());
  std::string out = size;
  out += data;
  out += "\r\n";
  return out;
}

}  // namespace waverley::server::http
