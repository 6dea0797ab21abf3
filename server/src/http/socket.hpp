// One accepted connection's socket, plain TCP or TLS (OpenSSL), non-blocking: what the
// connection loop and the stream threads read and write through.
#pragma once

#include <cstddef>
#include <string>

using SSL = struct ssl_st;
using SSL_CTX = struct ssl_ctx_st;

namespace waverley::server::http {

enum class Io {
  kDone,        // some bytes moved, or the handshake is complete
  kWouldBlock,  // wait for the socket and call again
  kClosed,      // the peer closed the connection
  kFailed,      // reset, or a TLS error
};

// The server's certificate and key (PEM files), loaded once.
class TlsContext {
 public:
  // Throws Error(kInvalidField) naming --tls-cert when the files do not load or do not match.
  TlsContext(const std::string& cert_file, const std::string& key_file);
  ~TlsContext();
  TlsContext(const TlsContext&) = delete;
  TlsContext& operator=(const TlsContext&) = delete;
  SSL_CTX* get() const { return ctx_; }

 private:
  SSL_CTX* ctx_ = nullptr;
};

class Socket {
 public:
  // Takes ownership of `fd`; TLS when `tls` is given.
  Socket(int fd, const TlsContext* tls);
  ~Socket();
  Socket(const Socket&) = delete;
  Socket& operator=(const Socket&) = delete;

  int fd() const { return fd_; }
  // Drives the TLS handshake (plain sockets have none: kDone at once).
  Io handshake();
  Io recv(char* buffer, std::size_t size, std::size_t& received);
  Io send(const char* data, std::size_t size, std::size_t& sent);
  // Ends the sending side (TLS: close_notify first), so that the peer reads the answer to its
  // end before the connection closes.
  void shutdown_write();

 private:
  Io tls_result(int ret) const;

  int fd_;
  SSL* ssl_ = nullptr;
  bool handshaken_ = false;
};

}  // namespace waverley::server::http
