// MQTT publishing through libmosquitto: its network thread (mosquitto_loop_start) connects,
// reconnects with back-off and resends unacknowledged QoS 1 messages; this file adds the
// bounded queue for messages published while disconnected, keeps their order, and counts.
// It speaks MQTT v5: a v3.1.1 broker acknowledges a publish its ACL denies like any other, a
// v5 one says so in the PUBACK's reason code (Mosquitto 2.0: 0x87 Not authorized).
#include "host/live/mqtt_publisher.h"

#include <unistd.h>

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <deque>
#include <fstream>
#include <mutex>
#include <map>
#include <set>

#include <mosquitto.h>
#include <mqtt_protocol.h>

namespace gazeflow {

namespace {

struct Message {
  std::string topic, payload;
  int qos = 0;
  bool retain = false;
};

std::once_flag lib_once;

// MQTT v5 reason codes below 0x80 are successes (0x10 "No matching subscribers" among them).
bool is_refusal(int reason_code) { return reason_code >= 0x80; }

Status check_message(const std::string& topic, const std::string& payload, int qos) {
  if (qos != 0 && qos != 1) return Status::Error("MQTT: QoS must be 0 or 1 (got " + std::to_string(qos) + ")");
  if (mosquitto_pub_topic_check(topic.c_str()) != MOSQ_ERR_SUCCESS)
    return Status::Error("MQTT: bad topic '" + topic + "'");
  if (payload.size() > 268435455u)  // the MQTT limit
    return Status::Error("MQTT: a " + std::to_string(payload.size()) + "-byte message for '" + topic +
                         "' exceeds MQTT's 256 MiB");
  return Status::Ok();
}

}  // namespace

struct MqttPublisher::Impl {
  MqttOptions options;
  mosquitto* mosq = nullptr;
  mutable std::mutex mutex;
  std::condition_variable changed;
  bool connected = false;
  bool refused = false;  // the broker answered a connection attempt with a refusal
  std::deque<Message> pending;  // QoS 1, waiting for a connection, oldest first
  std::map<int, std::string> unacked;  // mid -> topic of QoS 1 messages handed to libmosquitto
  MqttStats stats;
  std::string error;
  std::string denial;                  // the last one
  std::set<std::string> denied_topics;  // each is logged once
  // publish_confirmed's message: its mid once sent, and the broker's reason code once answered.
  int confirm_mid = -1, confirm_reason = -1;

  // Hands one message to libmosquitto (mutex held). MOSQ_ERR_NO_CONN: not sent.
  int send_locked(const Message& m, int* mid_out = nullptr) {
    int mid = 0;
    const int rc = mosquitto_publish(mosq, &mid, m.topic.c_str(), static_cast<int>(m.payload.size()),
                                     m.payload.data(), m.qos, m.retain);
    if (rc == MOSQ_ERR_SUCCESS && m.qos == 1) unacked[mid] = m.topic;
    if (mid_out) *mid_out = rc == MOSQ_ERR_SUCCESS ? mid : -1;
    return rc;
  }
  void enqueue_locked(Message m) {
    if (pending.size() >= options.max_queued) {
      pending.pop_front();
      ++stats.dropped_overflow;
    }
    pending.push_back(std::move(m));
  }
  // In order; stops at the first message the connection does not take.
  void drain_locked() {
    while (connected && !pending.empty()) {
      if (send_locked(pending.front()) != MOSQ_ERR_SUCCESS) break;
      pending.pop_front();
    }
  }

  // publish() with the mutex held; `sent_mid`: the mid when handed to libmosquitto now, else -1.
  Status publish_locked(Message m, int* sent_mid) {
    ++stats.published;
    if (sent_mid) *sent_mid = -1;
    // Behind queued messages a new one waits its turn, so that order holds.
    if (connected && (m.qos == 0 || pending.empty())) {
      const int rc = send_locked(m, sent_mid);
      if (rc == MOSQ_ERR_SUCCESS) return Status::Ok();
      if (rc != MOSQ_ERR_NO_CONN && rc != MOSQ_ERR_CONN_LOST)
        return Status::Error("MQTT publish to '" + m.topic + "': " + mosquitto_strerror(rc));
    }
    if (m.qos == 0) {
      ++stats.dropped_offline;
    } else {
      enqueue_locked(std::move(m));
      drain_locked();
    }
    return Status::Ok();
  }

  static void on_connect(mosquitto*, void* obj, int rc) {
    auto* self = static_cast<Impl*>(obj);
    std::lock_guard<std::mutex> lock(self->mutex);
    if (rc != 0) {
      // An MQTT v5 CONNACK carries a reason code (0x87 Not authorized for a wrong password);
      // below 0x80 it can only be a v3.1.1 return code.
      self->error = std::string("broker refused the connection: ") +
                    (is_refusal(rc) ? mosquitto_reason_string(rc) : mosquitto_connack_string(rc));
      self->refused = true;
      self->changed.notify_all();
      return;
    }
    self->connected = true;
    self->refused = false;
    ++self->stats.connects;
    self->error.clear();
    self->drain_locked();
    self->changed.notify_all();
  }
  static void on_disconnect(mosquitto*, void* obj, int rc) {
    auto* self = static_cast<Impl*>(obj);
    std::lock_guard<std::mutex> lock(self->mutex);
    self->connected = false;
    // rc 0: our own disconnect; else keep a refusal reason from on_connect if there is one.
    if (rc != 0 && self->error.empty())
      self->error = std::string("connection to the broker lost: ") + mosquitto_strerror(rc);
  }
  // A QoS 1 message's PUBACK (with its reason code), or a QoS 0 message written out (0).
  static void on_publish(mosquitto*, void* obj, int mid, int reason_code, const mosquitto_property*) {
    auto* self = static_cast<Impl*>(obj);
    std::string line;
    {
      std::lock_guard<std::mutex> lock(self->mutex);
      const auto it = self->unacked.find(mid);
      if (mid == self->confirm_mid) self->confirm_reason = reason_code;
      if (is_refusal(reason_code)) {
        const std::string topic = it != self->unacked.end() ? it->second : "?";
        ++self->stats.denied;
        self->denial = "broker denied publishing to '" + topic + "': " + mosquitto_reason_string(reason_code);
        if (self->denied_topics.insert(topic).second) line = self->denial;
      } else {
        ++self->stats.delivered;
      }
      if (it != self->unacked.end()) self->unacked.erase(it);
      self->changed.notify_all();
    }
    if (!line.empty() && self->options.log) self->options.log(line);
  }
};

Status parse_mqtt_url(const std::string& url, MqttOptions* options) {
  const std::string bad = "bad MQTT URL '" + url + "' (expected mqtt://HOST[:PORT] or mqtts://HOST[:PORT])";
  std::string rest;
  bool tls = false;
  if (url.rfind("mqtt://", 0) == 0) {
    rest = url.substr(7);
  } else if (url.rfind("mqtts://", 0) == 0) {
    rest = url.substr(8);
    tls = true;
  } else {
    return Status::Error(bad);
  }
  if (!rest.empty() && rest.back() == '/') rest.pop_back();
  int port = tls ? 8883 : 1883;
  const size_t colon = rest.rfind(':');
  if (colon != std::string::npos) {
    const std::string p = rest.substr(colon + 1);
    if (p.empty() || p.size() > 5 || p.find_first_not_of("0123456789") != std::string::npos)
      return Status::Error(bad);
    port = std::stoi(p);
    rest = rest.substr(0, colon);
  }
  if (rest.empty() || rest.find('/') != std::string::npos || port < 1 || port > 65535)
    return Status::Error(bad);
  options->host = rest;
  options->port = port;
  options->tls = tls;
  return Status::Ok();
}

MqttPublisher::MqttPublisher(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}

MqttPublisher::~MqttPublisher() {
  if (!impl_->mosq) return;
  mosquitto_disconnect(impl_->mosq);
  mosquitto_loop_stop(impl_->mosq, false);
  mosquitto_destroy(impl_->mosq);
}

Status MqttPublisher::Create(const MqttOptions& options, std::unique_ptr<MqttPublisher>* out) {
  if (options.host.empty() || options.port < 1 || options.port > 65535)
    return Status::Error("MQTT: bad broker address " + options.host + ":" + std::to_string(options.port));
  if (options.max_queued < 1) return Status::Error("MQTT: the QoS 1 queue must hold at least 1 message");
  if (options.tls && options.ca_file.empty())
    return Status::Error("MQTT: TLS needs a CA file to verify the broker");
  std::string user, password;
  if (!options.credentials_file.empty()) {
    std::ifstream in(options.credentials_file);
    std::string line;
    if (!in || !std::getline(in, line))
      return Status::Error(options.credentials_file + ": cannot read the MQTT credentials");
    if (!line.empty() && line.back() == '\r') line.pop_back();
    const size_t colon = line.find(':');
    if (colon == std::string::npos || colon == 0)
      return Status::Error(options.credentials_file + ": the first line must be username:password");
    user = line.substr(0, colon);
    password = line.substr(colon + 1);
  }

  std::call_once(lib_once, [] { mosquitto_lib_init(); });
  static std::atomic<int> clients{0};
  const std::string id = options.client_id.empty()
                             ? "gazeflow-" + std::to_string(getpid()) + "-" + std::to_string(clients++)
                             : options.client_id;
  auto impl = std::make_unique<Impl>();
  impl->options = options;
  // A clean session: this client never subscribes, and what it must not lose it keeps itself.
  impl->mosq = mosquitto_new(id.c_str(), true, impl.get());
  if (!impl->mosq) return Status::Error("MQTT: cannot create a client (out of memory)");
  auto publisher = std::unique_ptr<MqttPublisher>(new MqttPublisher(std::move(impl)));
  Impl& p = *publisher->impl_;
  mosquitto_connect_callback_set(p.mosq, &Impl::on_connect);
  mosquitto_disconnect_callback_set(p.mosq, &Impl::on_disconnect);
  mosquitto_publish_v5_callback_set(p.mosq, &Impl::on_publish);
  int rc = mosquitto_int_option(p.mosq, MOSQ_OPT_PROTOCOL_VERSION, MQTT_PROTOCOL_V5);
  if (rc != MOSQ_ERR_SUCCESS) return Status::Error(std::string("MQTT v5: ") + mosquitto_strerror(rc));
  if (!user.empty()) rc = mosquitto_username_pw_set(p.mosq, user.c_str(), password.c_str());
  if (rc != MOSQ_ERR_SUCCESS) return Status::Error(std::string("MQTT credentials: ") + mosquitto_strerror(rc));
  if (options.tls) {
    rc = mosquitto_tls_set(p.mosq, options.ca_file.c_str(), nullptr, nullptr, nullptr, nullptr);
    if (rc != MOSQ_ERR_SUCCESS)
      return Status::Error(options.ca_file + ": cannot use as the MQTT CA file: " + mosquitto_strerror(rc));
  }
  if (!options.will_topic.empty()) {
    rc = mosquitto_will_set(p.mosq, options.will_topic.c_str(),
                            static_cast<int>(options.will_payload.size()), options.will_payload.data(),
                            1, true);
    if (rc != MOSQ_ERR_SUCCESS)
      return Status::Error("MQTT last will on '" + options.will_topic + "': " + mosquitto_strerror(rc));
  }
  mosquitto_reconnect_delay_set(p.mosq, std::max(1, options.reconnect_min_s),
                                std::max(options.reconnect_min_s, options.reconnect_max_s), true);
  // A broker that is not there yet is not an error: the network thread keeps trying.
  rc = mosquitto_connect_async(p.mosq, options.host.c_str(), options.port, options.keepalive_s);
  if (rc == MOSQ_ERR_INVAL) return Status::Error("MQTT: bad broker address " + options.host);
  if (rc != MOSQ_ERR_SUCCESS) {
    std::lock_guard<std::mutex> lock(p.mutex);
    p.error = "cannot reach the broker at " + options.host + ":" + std::to_string(options.port) +
              ": " + mosquitto_strerror(rc);
  }
  rc = mosquitto_loop_start(p.mosq);
  if (rc != MOSQ_ERR_SUCCESS)
    return Status::Error(std::string("MQTT: cannot start the network thread: ") + mosquitto_strerror(rc));
  *out = std::move(publisher);
  return Status::Ok();
}

Status MqttPublisher::publish(const std::string& topic, const std::string& payload, int qos, bool retain) {
  if (Status s = check_message(topic, payload, qos); !s.ok()) return s;
  Impl& p = *impl_;
  std::lock_guard<std::mutex> lock(p.mutex);
  return p.publish_locked(Message{topic, payload, qos, retain}, nullptr);
}

bool MqttPublisher::flush(double timeout_s) {
  Impl& p = *impl_;
  std::unique_lock<std::mutex> lock(p.mutex);
  return p.changed.wait_for(lock, std::chrono::duration<double>(timeout_s),
                            [&] { return p.pending.empty() && p.unacked.empty(); });
}

MqttConnectOutcome MqttPublisher::wait_connected(double timeout_s) {
  Impl& p = *impl_;
  std::unique_lock<std::mutex> lock(p.mutex);
  p.changed.wait_for(lock, std::chrono::duration<double>(timeout_s),
                     [&] { return p.connected || p.refused; });
  if (p.connected) return MqttConnectOutcome::kConnected;
  return p.refused ? MqttConnectOutcome::kRefused : MqttConnectOutcome::kUnreachable;
}

MqttPublishOutcome MqttPublisher::publish_confirmed(const std::string& topic, const std::string& payload,
                                                    bool retain, double timeout_s) {
  if (!check_message(topic, payload, 1).ok()) return MqttPublishOutcome::kNoAnswer;
  Impl& p = *impl_;
  std::unique_lock<std::mutex> lock(p.mutex);
  int mid = -1;
  if (!p.publish_locked(Message{topic, payload, 1, retain}, &mid).ok() || mid < 0)
    return MqttPublishOutcome::kNoAnswer;  // queued behind others, or for a connection to come
  p.confirm_mid = mid;
  p.confirm_reason = -1;
  p.changed.wait_for(lock, std::chrono::duration<double>(timeout_s), [&] { return p.confirm_reason >= 0; });
  const int reason = p.confirm_reason;
  p.confirm_mid = -1;
  if (reason < 0) return MqttPublishOutcome::kNoAnswer;
  return is_refusal(reason) ? MqttPublishOutcome::kDenied : MqttPublishOutcome::kAccepted;
}

MqttStats MqttPublisher::stats() const {
  std::lock_guard<std::mutex> lock(impl_->mutex);
  MqttStats s = impl_->stats;
  s.queued = static_cast<int64_t>(impl_->pending.size());
  s.connected = impl_->connected;
  return s;
}

std::string MqttPublisher::last_error() const {
  std::lock_guard<std::mutex> lock(impl_->mutex);
  return impl_->error;
}

std::string MqttPublisher::last_denial() const {
  std::lock_guard<std::mutex> lock(impl_->mutex);
  return impl_->denial;
}

}  // namespace gazeflow
