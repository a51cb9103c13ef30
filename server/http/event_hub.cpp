#include "http/event_hub.hpp"

#include <algorithm>

namespace legtune::server {

std::optional<std::string> EventHub::Subscriber::next(std::chrono::milliseconds timeout) {
  std::unique_lock lock(mutex_);
  ready_.wait_for(lock, timeout, [this] { return closed_ || !queue_.empty(); });
  if (!queue_.empty()) {
    std::string text = std::move(queue_.front());
    queue_.pop_front();
    return text;
  }
  if (closed_) return std::nullopt;
  return std::string();
}

void EventHub::Subscriber::push(const std::string& text) {
  {
    std::lock_guard lock(mutex_);
    queue_.push_back(text);
  }
  ready_.notify_all();
}

void EventHub::Subscriber::close() {
  {
    std::lock_guard lock(mutex_);
    closed_ = true;
  }
  ready_.notify_all();
}

std::shared_ptr<EventHub::Subscriber> EventHub::subscribe(const std::string& topic) {
  auto subscriber = std::make_shared<Subscriber>(topic);
  std::lock_guard lock(mutex_);
  if (closed_) subscriber->close();
  subscribers_.push_back(subscriber);
  return subscriber;
}

std::shared_ptr<EventHub::Subscriber> EventHub::try_subscribe(const std::string& topic,
                                                              std::size_t limit) {
  std::lock_guard lock(mutex_);
  if (subscribers_.size() >= limit) return nullptr;
  auto subscriber = std::make_shared<Subscriber>(topic);
  if (closed_) subscriber->close();
  subscribers_.push_back(subscriber);
  return subscriber;
}

void EventHub::unsubscribe(const std::shared_ptr<Subscriber>& subscriber) {
  std::lock_guard lock(mutex_);
  std::erase(subscribers_, subscriber);
}

std::string EventHub::format(const std::string& event, const nlohmann::json& data) {
  return "event: " + event + "\ndata: " + data.dump() + "\n\n";
}

void EventHub::publish(const std::string& topic, const std::string& event,
                       const nlohmann::json& data) {
  const std::string text = format(event, data);
  std::lock_guard lock(mutex_);
  for (const auto& s : subscribers_)
    if (s->topic() == topic) s->push(text);
}

void EventHub::close_all() {
  std::lock_guard lock(mutex_);
  closed_ = true;
  for (const auto& s : subscribers_) s->close();
}

std::size_t EventHub::subscribers() const {
  std::lock_guard lock(mutex_);
  return subscribers_.size();
}

std::string patient_topic(long long patient_id) {
  return "patient/" + std::to_string(patient_id);
}

}  // namespace legtune::server
