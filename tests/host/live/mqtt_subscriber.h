// An MQTT subscriber for tests (libmosquitto): subscribes to "gazeflow/#" at QoS 1 and keeps
// every message; with a client id its session is durable across a broker restart.
#pragma once
#include <mosquitto.h>

#include <chrono>
#include <condition_variable>
#include <mutex>
#include <string>
#include <vector>

namespace gazeflow::testing {

inline constexpr const char* kSubscriberUser = "rig1";
inline constexpr const char* kSubscriberPassword = "s3cret:with-colon";

struct Received {
  std::string topic, payload;
  bool retain = false;
};

class Subscriber {
 public:
  Subscriber(int port, const std::string& id = "", const char* user = kSubscriberUser,
             const char* password = kSubscriberPassword) {
    mosquitto_lib_init();
    mosq_ = mosquitto_new(id.empty() ? nullptr : id.c_str(), id.empty(), this);
    mosquitto_username_pw_set(mosq_, user, password);
    mosquitto_connect_callback_set(mosq_, [](mosquitto* m, void*, int rc) {
      if (rc == 0) mosquitto_subscribe(m, nullptr, "gazeflow/#", 1);
    });
    mosquitto_subscribe_callback_set(mosq_, [](mosquitto*, void* obj, int, int, const int*) {
      auto* self = static_cast<Subscriber*>(obj);
      std::lock_guard<std::mutex> lock(self->mutex_);
      self->subscribed_ = true;
      self->cv_.notify_all();
    });
    mosquitto_message_callback_set(mosq_, [](mosquitto*, void* obj, const mosquitto_message* m) {
      auto* self = static_cast<Subscriber*>(obj);
      std::lock_guard<std::mutex> lock(self->mutex_);
      self->messages_.push_back({m->topic, std::string(static_cast<const char*>(m->payload), m->payloadlen),
                                 m->retain});
      self->cv_.notify_all();
    });
    mosquitto_reconnect_delay_set(mosq_, 1, 1, false);
    mosquitto_connect_async(mosq_, "127.0.0.1", port, 10);
    mosquitto_loop_start(mosq_);
  }
  ~Subscriber() {
    mosquitto_disconnect(mosq_);
    mosquitto_loop_stop(mosq_, false);
    mosquitto_destroy(mosq_);
  }
  bool wait_subscribed(double s = 10) {
    std::unique_lock<std::mutex> lock(mutex_);
    return cv_.wait_for(lock, std::chrono::duration<double>(s), [&] { return subscribed_; });
  }
  // Waits until `pred(messages)` holds; returns a copy of the messages either way.
  template <class P>
  std::vector<Received> wait_for(P pred, double s = 15) {
    std::unique_lock<std::mutex> lock(mutex_);
    cv_.wait_for(lock, std::chrono::duration<double>(s), [&] { return pred(messages_); });
    return messages_;
  }

 private:
  mosquitto* mosq_ = nullptr;
  std::mutex mutex_;
  std::condition_variable cv_;
  bool subscribed_ = false;
  std::vector<Received> messages_;
};

}  // namespace gazeflow::testing
