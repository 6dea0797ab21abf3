#include "socket.hpp"

#include "waverley/protocol/error.hpp"

#include <openssl/err.h>
#include <openssl/ssl.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>

namespace waverley::server::http {
namespace {

Io errno_result() {
  if (errno == EAGAIN || errno == EWOULDBLOCK || errno == EINTR) return Io::kWouldBlock;
  return Io::kFailed;
}

}  // namespace

TlsContext::TlsContext(const std::string& cert_file, const std::string& key_file)
    : ctx_(SSL_CTX_new(TLS_server_method())) {
  const bool loaded = ctx_ != nullptr && SSL_CTX_set_min_proto_version(ctx_, TLS1_2_VERSION) == 1 &&
                      SSL_CTX_use_certificate_chain_file(ctx_, cert_file.c_str()) == 1 &&
                      SSL_CTX_use_PrivateKey_file(ctx_, key_file.c_str(), SSL_FILETYPE_PEM) == 1 &&
                      SSL_CTX_check_private_key(ctx_) == 1;
  if (!loaded) {
    if (ctx_ != nullptr) SSL_CTX_free(ctx_);
    ERR_clear_error();
    throw Error(ErrorCode::kInvalidField,
                "cannot load the TLS certificate " + cert_file + " with the key " + key_file,
                "--tls-cert");
  }
  // Answers are written in pieces as the socket takes them, from a buffer that may move.
  SSL_CTX_set_mode(ctx_, SSL_MODE_ENABLE_PARTIAL_WRITE | SSL_MODE_ACCEPT_MOVING_WRITE_BUFFER);
}

TlsContext::~TlsContext() { SSL_CTX_free(ctx_); }

Socket::Socket(int fd, const TlsContext* tls) : fd_(fd) {
  if (tls == nullptr) {
    handshaken_ = true;
    return;
  }
  ssl_ = SSL_new(tls->get());
  if (ssl_ != nullptr) SSL_set_fd(ssl_, fd_);
}

Socket::~Socket() {
  if (ssl_ != nullptr) SSL_free(ssl_);
  ::close(fd_);
}

Io Socket::tls_result(int ret) const {
  switch (SSL_get_error(ssl_, ret)) {
    case SSL_ERROR_WANT_READ:
    case SSL_ERROR_WANT_WRITE:
      return Io::kWouldBlock;
    case SSL_ERROR_ZERO_RETURN:
      return Io::kClosed;
    case SSL_ERROR_SYSCALL:
      return ret == 0 ? Io::kClosed : errno_result();
    default:
      return Io::kFailed;
  }
}

Io Socket::handshake() {
  if (handshaken_) return Io::kDone;
  if (ssl_ == nullptr) return Io::kFailed;
  ERR_clear_error();
  const int ret = SSL_accept(ssl_);
  if (ret == 1) {
    handshaken_ = true;
    return Io::kDone;
  }
  const Io r = tls_result(ret);
  return r == Io::kClosed ? Io::kFailed : r;
}

Io Socket::recv(char* buffer, std::size_t size, std::size_t& received) {
  received = 0;
  if (ssl_ == nullptr) {
    const ssize_t n = ::recv(fd_, buffer, size, 0);
    if (n > 0) received = static_cast<std::size_t>(n);
    return n > 0 ? Io::kDone : n == 0 ? Io::kClosed : errno_result();
  }
  ERR_clear_error();
  const int ret = SSL_read_ex(ssl_, buffer, size, &received);
  return ret == 1 ? Io::kDone : tls_result(ret);
}

Io Socket::send(const char* data, std::size_t size, std::size_t& sent) {
  sent = 0;
  if (ssl_ == nullptr) {
    const ssize_t n = ::send(fd_, data, size, MSG_NOSIGNAL);
    if (n >= 0) sent = static_cast<std::size_t>(n);
    return n >= 0 ? Io::kDone : errno_result();
  }
  ERR_clear_error();
  const int ret = SSL_write_ex(ssl_, data, size, &sent);
  return ret == 1 ? Io::kDone : tls_result(ret);
}

void Socket::shutdown_write() {
  if (ssl_ != nullptr && handshaken_) {
    ERR_clear_error();
    SSL_shutdown(ssl_);  // best effort: sends close_notify, does not wait for the peer's
  }
  ::shutdown(fd_, SHUT_WR);
}

}  // namespace waverley::server::http
