// The listening socket, and the descriptor limit it needs.
#pragma once

#include <sys/socket.h>

#include <cstddef>
#include <string>
#include <utility>

namespace waverley::server::http {

class ListenSocket {
 public:
  // Binds host:port (port 0: any free one) and listens, non-blocking; throws Error naming
  // --host or --port when it cannot.
  ListenSocket(const std::string& host, int port);
  ~ListenSocket();
  ListenSocket(const ListenSocket&) = delete;
  ListenSocket& operator=(const ListenSocket&) = delete;

  int fd() const { return fd_; }
  int port() const { return port_; }

 private:
  int fd_ = -1;
  int port_ = 0;
};

// The numeric address and port of a peer.
std::pair<std::string, int> peer_address(const sockaddr_storage& addr);

// Raises the soft limit on open descriptors to the hard one and returns it: each connection
// takes one, and the default soft limit (1024) is below the default connection cap.
std::size_t raise_descriptor_limit();

}  // namespace waverley::server::http
