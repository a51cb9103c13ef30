#include "http/guarded_server.hpp"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <condition_variable>
#include <deque>
#include <mutex>
#include <thread>
#include <vector>

namespace legtune::server {

namespace {

using Clock = std::chrono::steady_clock;

/// A pool that starts a thread when every one it has is busy, up to `max_threads` (then jobs
/// wait). Above the connection cap, so a refused connection is answered at once.
class GrowingThreadPool : public httplib::TaskQueue {
 public:
  explicit GrowingThreadPool(std::size_t max_threads) : max_threads_(max_threads) {}
  ~GrowingThreadPool() override = default;

  void enqueue(std::function<void()> fn) override {
    {
      std::lock_guard lock(mutex_);
      jobs_.push_back(std::move(fn));
      if (idle_ < jobs_.size() && threads_.size() < max_threads_)
        threads_.emplace_back([this] { work(); });
    }
    ready_.notify_one();
  }

  void shutdown() override {
    {
      std::lock_guard lock(mutex_);
      stopping_ = true;
    }
    ready_.notify_all();
    // No thread is added once stopping_ is set (enqueue is called only by the accept loop, which
    // has ended when shutdown is called).
    for (auto& t : threads_) t.join();
  }

 private:
  void work() {
    std::unique_lock lock(mutex_);
    for (;;) {
      ++idle_;
      ready_.wait(lock, [this] { return stopping_ || !jobs_.empty(); });
      --idle_;
      if (jobs_.empty()) return;  // stopping, nothing left
      auto fn = std::move(jobs_.front());
      jobs_.pop_front();
      lock.unlock();
      fn();
      lock.lock();
    }
  }

  std::size_t max_threads_;
  std::mutex mutex_;
  std::condition_variable ready_;
  std::deque<std::function<void()>> jobs_;
  std::vector<std::thread> threads_;
  std::size_t idle_ = 0;
  bool stopping_ = false;
};

int millis_until(Clock::time_point deadline) {
  const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - Clock::now());
  return static_cast<int>(std::max<long long>(0, left.count()));
}

/// Polls in slices, so a stopping server is noticed within 100 ms; false on timeout or error.
bool wait_for(socket_t sock, short events, Clock::time_point deadline,
              const std::atomic<socket_t>& listening) {
  for (;;) {
    if (listening == INVALID_SOCKET) return false;
    pollfd p{sock, events, 0};
    const int wait = std::min(millis_until(deadline), 100);
    const int ready = ::poll(&p, 1, wait);
    if (ready > 0) return (p.revents & (events | POLLHUP | POLLERR)) != 0;
    if (ready < 0 && errno != EINTR) return false;
    if (ready == 0 && wait == 0) return false;
  }
}

void address_of(socket_t sock, bool peer, std::string& ip, int& port) {
  sockaddr_storage addr{};
  socklen_t len = sizeof(addr);
  auto* a = reinterpret_cast<sockaddr*>(&addr);
  if ((peer ? ::getpeername(sock, a, &len) : ::getsockname(sock, a, &len)) != 0) return;
  char text[INET6_ADDRSTRLEN] = {};
  if (addr.ss_family == AF_INET) {
    const auto* v4 = reinterpret_cast<const sockaddr_in*>(&addr);
    ::inet_ntop(AF_INET, &v4->sin_addr, text, sizeof(text));
    port = ntohs(v4->sin_port);
  } else if (addr.ss_family == AF_INET6) {
    const auto* v6 = reinterpret_cast<const sockaddr_in6*>(&addr);
    ::inet_ntop(AF_INET6, &v6->sin6_addr, text, sizeof(text));
    port = ntohs(v6->sin6_port);
  }
  ip = text;
}

/// A socket stream whose reads stop at a deadline for the whole request line and headers, then
/// for the body: cpp-httplib's own timeout is per read, which a byte a second never reaches.
class DeadlineStream : public httplib::Stream {
 public:
  DeadlineStream(socket_t sock, const std::atomic<socket_t>& listening, Clock::time_point deadline,
                 std::chrono::milliseconds write_timeout)
      : sock_(sock), listening_(listening), deadline_(deadline), write_timeout_(write_timeout) {}

  void set_deadline(Clock::time_point deadline) { deadline_ = deadline; }

  bool is_readable() const override {
    return buffered() > 0 || wait_for(sock_, POLLIN, deadline_, listening_);
  }
  bool is_writable() const override {
    if (!wait_for(sock_, POLLOUT, Clock::now() + write_timeout_, listening_)) return false;
    // Notices a client that left: a readable socket with nothing to read is closed.
    pollfd p{sock_, POLLIN, 0};
    if (::poll(&p, 1, 0) <= 0) return true;
    char byte = 0;
    return ::recv(sock_, &byte, 1, MSG_PEEK | MSG_DONTWAIT) > 0;
  }
  ssize_t read(char* ptr, std::size_t size) override {
    if (buffered() == 0) {
      if (!wait_for(sock_, POLLIN, deadline_, listening_)) return -1;
      const ssize_t n = ::recv(sock_, buffer_.data(), buffer_.size(), MSG_DONTWAIT);
      if (n <= 0) return n == 0 ? 0 : -1;
      begin_ = 0;
      end_ = static_cast<std::size_t>(n);
    }
    const std::size_t n = std::min(size, buffered());
    std::copy_n(buffer_.data() + begin_, n, ptr);
    begin_ += n;
    return static_cast<ssize_t>(n);
  }
  ssize_t write(const char* ptr, std::size_t size) override {
    if (!wait_for(sock_, POLLOUT, Clock::now() + write_timeout_, listening_)) return -1;
    return ::send(sock_, ptr, size, MSG_NOSIGNAL);
  }
  void get_remote_ip_and_port(std::string& ip, int& port) const override {
    address_of(sock_, true, ip, port);
  }
  void get_local_ip_and_port(std::string& ip, int& port) const override {
    address_of(sock_, false, ip, port);
  }
  socket_t socket() const override { return sock_; }

 private:
  std::size_t buffered() const { return end_ - begin_; }

  socket_t sock_;
  const std::atomic<socket_t>& listening_;
  Clock::time_point deadline_;
  std::chrono::milliseconds write_timeout_;
  std::array<char, 4096> buffer_{};
  std::size_t begin_ = 0;
  std::size_t end_ = 0;
};

void refuse_busy(socket_t sock, std::size_t limit) {
  const std::string body = R"({"error":"the service has )" + std::to_string(limit) +
                           R"( connections open, its limit: try again shortly"})";
  const std::string reply =
      "HTTP/1.1 503 Service Unavailable\r\nConnection: close\r\n"
      "Content-Type: application/json; charset=utf-8\r\nRetry-After: 1\r\n"
      "Content-Length: " +
      std::to_string(body.size()) + "\r\n\r\n" + body;
  (void)::send(sock, reply.data(), reply.size(), MSG_NOSIGNAL | MSG_DONTWAIT);
}

}  // namespace

GuardedServer::GuardedServer(ConnectionLimits limits, std::size_t max_body_bytes)
    : limits_(limits), max_body_bytes_(max_body_bytes) {
  const std::size_t threads = limits_.max_connections + 32;
  new_task_queue = [threads] { return new GrowingThreadPool(threads); };
  set_payload_max_length(max_body_bytes);
}

bool GuardedServer::process_and_close_socket(socket_t sock) {
  if (open_.fetch_add(1) >= limits_.max_connections) {
    refuse_busy(sock, limits_.max_connections);
  } else {
    serve_connection(sock);
  }
  open_.fetch_sub(1);
  ::shutdown(sock, SHUT_RDWR);
  ::close(sock);
  return true;
}

void GuardedServer::serve_connection(socket_t sock) {
  const std::chrono::milliseconds write_timeout(write_timeout_sec_ * 1000 +
                                                write_timeout_usec_ / 1000);
  for (std::size_t served = 0; served < keep_alive_max_count_; ++served) {
    const auto idle_until =
        Clock::now() + (served == 0 ? limits_.header_deadline : limits_.idle_timeout);
    if (!wait_for(sock, POLLIN, idle_until, svr_sock_)) return;
    DeadlineStream stream(sock, svr_sock_, Clock::now() + limits_.header_deadline, write_timeout);
    bool connection_closed = false;
    const bool last = served + 1 == keep_alive_max_count_;
    const bool ok = process_request(stream, last, connection_closed, [&](httplib::Request&) {
      stream.set_deadline(Clock::now() + limits_.body_deadline);
    });
    if (!ok || connection_closed) return;
  }
}

BodyRead read_body_bounded(const httplib::ContentReader& reader, std::size_t max_bytes,
                           std::string& body) {
  bool too_large = false;
  const bool ok = reader([&](const char* data, std::size_t n) {
    if (n > max_bytes - body.size()) {
      too_large = true;
      return false;
    }
    body.append(data, n);
    return true;
  });
  if (too_large) return BodyRead::kTooLarge;
  return ok ? BodyRead::kComplete : BodyRead::kBroken;
}

}  // namespace legtune::server
