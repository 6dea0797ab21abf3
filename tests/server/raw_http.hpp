// A raw TCP client for the HTTP layer's tests: sends exactly the bytes a test gives (partial
// heads, bad framing, half-closes) and reads what comes back, which httplib's client cannot.
#pragma once

#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <chrono>
#include <optional>
#include <string>
#include <string_view>

namespace waverley::server::testing {

class RawConnection {
 public:
  explicit RawConnection(int port) {
    fd_ = ::socket(AF_INET, SOCK_STREAM, 0);
    sockaddr_in addr{};
    addr.sin_family = AF_INET;
    addr.sin_port = htons(static_cast<std::uint16_t>(port));
    addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    connected_ = ::connect(fd_, reinterpret_cast<sockaddr*>(&addr), sizeof addr) == 0;
  }
  ~RawConnection() {
    if (fd_ >= 0) ::close(fd_);
  }
  RawConnection(const RawConnection&) = delete;
  RawConnection& operator=(const RawConnection&) = delete;

  bool connected() const { return connected_; }
  bool send(std::string_view bytes) {
    while (!bytes.empty()) {
      const ssize_t n = ::send(fd_, bytes.data(), bytes.size(), MSG_NOSIGNAL);
      if (n <= 0) return false;
      bytes.remove_prefix(static_cast<std::size_t>(n));
    }
    return true;
  }
  void shutdown_write() { ::shutdown(fd_, SHUT_WR); }

  // Everything received until the peer closes or `timeout` passes with nothing more.
  std::string read_until_close(std::chrono::milliseconds timeout = std::chrono::seconds(10)) {
    std::string out;
    while (read_some(out, timeout)) {
    }
    return out;
  }
  // One answer: the head, then Content-Length bytes of body (or until close).
  std::string read_answer(std::chrono::milliseconds timeout = std::chrono::seconds(10)) {
    while (true) {
      const std::size_t end = buffer_.find("\r\n\r\n");
      if (end != std::string::npos) {
        const std::size_t body = body_length(buffer_.substr(0, end));
        if (buffer_.size() >= end + 4 + body) {
          std::string answer = buffer_.substr(0, end + 4 + body);
          buffer_.erase(0, end + 4 + body);
          return answer;
        }
      }
      if (!read_some(buffer_, timeout)) {
        std::string rest;
        rest.swap(buffer_);
        return rest;
      }
    }
  }
  // True when the server closed the connection within `timeout` (EOF or reset).
  bool closed_within(std::chrono::milliseconds timeout) {
    std::string ignored;
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    while (std::chrono::steady_clock::now() < deadline) {
      if (!read_some(ignored, std::chrono::duration_cast<std::chrono::milliseconds>(
                                  deadline - std::chrono::steady_clock::now()))) {
        return closed_;
      }
    }
    return false;
  }

 private:
  static std::size_t body_length(const std::string& head) {
    const std::string key = "Content-Length: ";
    const std::size_t at = head.find(key);
    return at == std::string::npos ? 0 : std::stoul(head.substr(at + key.size()));
  }
  // False on close or timeout.
  bool read_some(std::string& out, std::chrono::milliseconds timeout) {
    pollfd p{fd_, POLLIN, 0};
    if (::poll(&p, 1, static_cast<int>(timeout.count())) <= 0) return false;
    char buf[65536];
    const ssize_t n = ::recv(fd_, buf, sizeof buf, 0);
    if (n <= 0) {
      closed_ = true;
      return false;
    }
    out.append(buf, static_cast<std::size_t>(n));
    return true;
  }

  int fd_ = -1;
  bool connected_ = false;
  bool closed_ = false;
  std::string buffer_;
};

// The status code of an answer's status line (0 when there is none).
inline int answer_status(const std::string& answer) {
  if (answer.rfind("HTTP/1.1 ", 0) != 0 || answer.size() < 12) return 0;
  return std::stoi(answer.substr(9, 3));
}

inline std::string answer_body(const std::string& answer) {
  const std::size_t end = answer.find("\r\n\r\n");
  return end == std::string::npos ? std::string() : answer.substr(end + 4);
}

}  // namespace waverley::server::testing
