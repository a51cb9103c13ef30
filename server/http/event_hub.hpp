#pragma once
#include <chrono>
#include <condition_variable>
#include <deque>
#include <memory>
#include <mutex>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

// Server-Sent Events fan-out. A subscriber listens to one topic ("status", "patient/7"); publish
// queues the event text for every subscriber of the topic and wakes them. Each SSE response
// holds one subscriber and waits on it (with a timeout, to send keep-alive comments and notice a
// closed connection). close_all() ends every stream (server shutdown).

namespace legtune::server {

class EventHub {
 public:
  class Subscriber {
   public:
    explicit Subscriber(std::string topic) : topic_(std::move(topic)) {}
    /// The next queued event text, "" after `timeout` without one, nullopt once closed.
    std::optional<std::string> next(std::chrono::milliseconds timeout);
    const std::string& topic() const { return topic_; }

   private:
    friend class EventHub;
    void push(const std::string& text);
    void close();

    std::string topic_;
    std::mutex mutex_;
    std::condition_variable ready_;
    std::deque<std::string> queue_;
    bool closed_ = false;
  };

  std::shared_ptr<Subscriber> subscribe(const std::string& topic);
  /// As subscribe, or nullptr when `limit` subscribers are open already (checked and added under
  /// one lock, so concurrent streams cannot overshoot it).
  std::shared_ptr<Subscriber> try_subscribe(const std::string& topic, std::size_t limit);
  void unsubscribe(const std::shared_ptr<Subscriber>& subscriber);
  /// Queues "event: <event>\ndata: <json>\n\n" for every subscriber of `topic`.
  void publish(const std::string& topic, const std::string& event, const nlohmann::json& data);
  void close_all();
  std::size_t subscribers() const;

  /// The SSE text of one event.
  static std::string format(const std::string& event, const nlohmann::json& data);

 private:
  mutable std::mutex mutex_;
  std::vector<std::shared_ptr<Subscriber>> subscribers_;
  bool closed_ = false;
};

std::string patient_topic(long long patient_id);

}  // namespace legtune::server
