#include "stream_runner.hpp"

#include "response_writer.hpp"

#include <poll.h>
#include <sys/socket.h>

#include <cerrno>

namespace waverley::server::http {

bool write_fully(Socket& socket, std::string_view data, std::chrono::milliseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (!data.empty()) {
    std::size_t n = 0;
    const Io r = socket.send(data.data(), data.size(), n);
    if (r == Io::kDone) {
      data.remove_prefix(n);
      continue;
    }
    if (r != Io::kWouldBlock) return false;
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
        deadline - std::chrono::steady_clock::now());
    if (left.count() <= 0) return false;
    // TLS may need to read (a key update) before it can write: wait for either.
    pollfd p{socket.fd(), POLLOUT | POLLIN, 0};
    if (::poll(&p, 1, static_cast<int>(left.count())) < 0 && errno != EINTR) return false;
  }
  return true;
}

bool peer_still_there(int fd) {
  pollfd p{fd, POLLIN | POLLRDHUP, 0};
  if (::poll(&p, 1, 0) <= 0) return true;
  if ((p.revents & (POLLRDHUP | POLLHUP | POLLERR)) != 0) return false;
  // Readable: a client of an event stream sends nothing, so this is its EOF or stray bytes.
  char byte;
  return ::recv(fd, &byte, 1, MSG_PEEK | MSG_DONTWAIT) > 0;
}

StreamRunner::~StreamRunner() {
  std::map<std::uint64_t, std::thread> threads;
  {
    std::lock_guard lock(mutex_);
    threads.swap(threads_);
  }
  for (auto& [id, t] : threads) t.join();
}

void StreamRunner::start(Socket* socket, std::shared_ptr<httplib::Response> res, std::string head,
                         std::function<void()> finished) {
  reap();
  std::lock_guard lock(mutex_);
  const std::uint64_t id = next_id_++;
  threads_.emplace(id, std::thread([this, id, socket, res = std::move(res), head = std::move(head),
                                    finished = std::move(finished)] {
                     run(*socket, *res, head);
                     finished();
                     std::lock_guard done(mutex_);
                     ended_.push_back(id);
                   }));
}

void StreamRunner::reap() {
  std::vector<std::thread> done;
  {
    std::lock_guard lock(mutex_);
    for (std::uint64_t id : ended_) {
      const auto it = threads_.find(id);
      done.push_back(std::move(it->second));
      threads_.erase(it);
    }
    ended_.clear();
  }
  for (std::thread& t : done) t.join();
}

void StreamRunner::run(Socket& socket, const httplib::Response& res,
                       const std::string& head) const {
  if (!write_fully(socket, head, write_timeout_)) return;
  bool ok = true;
  bool done = false;
  httplib::DataSink sink;
  sink.write = [&](const char* data, std::size_t size) {
    ok = ok && write_fully(socket, chunk_bytes(std::string_view(data, size)), write_timeout_);
    return ok;
  };
  sink.done = [&] { done = true; };
  sink.is_writable = [&] { return ok && peer_still_there(socket.fd()); };
  // Chunked providers take no offset that matters (the events route keeps its own position).
  while (ok && !done && res.content_provider_(0, 0, sink)) {
  }
  if (ok && done) write_fully(socket, chunk_bytes({}), write_timeout_);
}

}  // namespace waverley::server::http
