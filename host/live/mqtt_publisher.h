// Publishes gazeflow's results to an MQTT broker (Eclipse Mosquitto's client library) without
// ever blocking the caller on the network, and without losing QoS 1 messages while the broker
// is away: they wait in a bounded queue and go out, in order, when the connection is back.
//
//   MqttOptions o;  parse_mqtt_url("mqtt://127.0.0.1:1883", &o);  o.credentials_file = "...";
//   std::unique_ptr<MqttPublisher> mqtt;  MqttPublisher::Create(o, &mqtt);
//   mqtt->publish("gazeflow/rig1/event", json, 1, false);
//   mqtt->flush(5.0);  // before exit: wait until the broker has acknowledged every QoS 1 message
#pragma once
#include <cstdint>
#include <memory>
#include <string>

#include "base/status.h"

namespace gazeflow {

struct MqttOptions {
  std::string host = "127.0.0.1";
  int port = 1883;
  bool tls = false;          // mqtts:// URLs; verified against ca_file
  std::string ca_file;       // PEM; required with tls
  // A file whose first line is "username:password" (never given on the command line).
  std::string credentials_file;
  std::string client_id;     // empty: "gazeflow-<pid>-<n>"
  int keepalive_s = 10;
  // Reconnection back-off, doubling from the first delay up to the last.
  int reconnect_min_s = 1, reconnect_max_s = 8;
  // QoS 1 messages held while the broker is away; past this the oldest are dropped (counted).
  size_t max_queued = 10000;
  // Last will, sent by the broker if this client vanishes (empty topic: none). Retained.
  std::string will_topic, will_payload;
};

// "mqtt://HOST[:PORT]" (default port 1883) or "mqtts://HOST[:PORT]" (TLS, default 8883).
Status parse_mqtt_url(const std::string& url, MqttOptions* options);

struct MqttStats {
  int64_t published = 0;         // publish() calls accepted
  int64_t delivered = 0;         // QoS 1 messages the broker acknowledged, QoS 0 ones sent
  int64_t queued = 0;            // QoS 1 messages waiting for a connection now
  int64_t dropped_offline = 0;   // QoS 0 messages published while disconnected
  int64_t dropped_overflow = 0;  // QoS 1 messages dropped because the queue was full
  int64_t connects = 0;          // successful connections (1 + reconnections)
  bool connected = false;
};

enum class MqttConnectOutcome { kConnected, kRefused, kUnreachable };

class MqttPublisher {
 public:
  // Starts the client's network thread and its first connection attempt; returns at once. An
  // error only for bad options (an unreadable credentials file, a bad CA file): an absent
  // broker is retried with back-off, and last_error() says why it is not connected.
  static Status Create(const MqttOptions& options, std::unique_ptr<MqttPublisher>* out);
  ~MqttPublisher();
  MqttPublisher(const MqttPublisher&) = delete;
  MqttPublisher& operator=(const MqttPublisher&) = delete;

  // Thread-safe and non-blocking. QoS 0: sent when connected, else dropped (counted). QoS 1:
  // sent, or queued until the connection returns; messages of one publisher keep their order.
  Status publish(const std::string& topic, const std::string& payload, int qos, bool retain);
  // Waits up to `timeout_s` for every QoS 1 message to be acknowledged; false on timeout.
  bool flush(double timeout_s);
  // Waits up to `timeout_s` for a connection or for the broker to refuse one (credentials, ACL
  // of the client id): what a command checks before it starts, to fail fast on a wrong
  // password while an absent broker is only retried.
  MqttConnectOutcome wait_connected(double timeout_s);
  MqttStats stats() const;
  // Why the last connection attempt failed or the connection dropped ("" while it is fine).
  std::string last_error() const;

  struct Impl;  // libmosquitto state (mqtt_publisher.cc)

 private:
  explicit MqttPublisher(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace gazeflow
