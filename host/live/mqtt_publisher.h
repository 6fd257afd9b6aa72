// Publishes gazeflow's results to an MQTT broker (Eclipse Mosquitto's client library) without
// ever blocking the caller on the network, and without losing QoS 1 messages while the broker
// is away: they wait in a bounded queue and go out, in order, when the connection is back.
// MQTT v5, so that a QoS 1 message the broker refuses (its ACL) is known and counted.
//
//   MqttOptions o;  parse_mqtt_url("mqtt://127.0.0.1:1883", &o);  o.credentials_file = "...";
//   std::unique_ptr<MqttPublisher> mqtt;  MqttPublisher::Create(o, &mqtt);
//   mqtt->publish("gazeflow/rig1/event", json, 1, false);
//   mqtt->flush(5.0);  // before exit: wait until the broker has acknowledged every QoS 1 message
#pragma once
#include <cstdint>
#include <functional>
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
  // Lines for a person: the first denial of each topic (topic and the broker's reason). Called
  // on libmosquitto's network thread, with no lock of the publisher held.
  std::function<void(const std::string&)> log;
};

// "mqtt://HOST[:PORT]" (default port 1883) or "mqtts://HOST[:PORT]" (TLS, default 8883).
Status parse_mqtt_url(const std::string& url, MqttOptions* options);

struct MqttStats {
  int64_t published = 0;         // publish() calls accepted
  int64_t delivered = 0;         // QoS 1 messages the broker accepted, QoS 0 ones sent
  // QoS 1 messages the broker acknowledged with a refusal (an MQTT v5 PUBACK reason >= 0x80:
  // "Not authorized" from its ACL, a quota): acknowledged, so never resent, and not delivered.
  // QoS 0 messages get no acknowledgement: a broker drops a denied one unseen (docs/live.md).
  int64_t denied = 0;
  int64_t queued = 0;            // QoS 1 messages waiting for a connection now
  int64_t dropped_offline = 0;   // QoS 0 messages published while disconnected
  int64_t dropped_overflow = 0;  // QoS 1 messages dropped because the queue was full
  int64_t connects = 0;          // successful connections (1 + reconnections)
  bool connected = false;
};

enum class MqttConnectOutcome { kConnected, kRefused, kUnreachable };
// What the broker answered to one QoS 1 message: accepted, denied, or nothing in time (not
// connected, or no acknowledgement within the wait).
enum class MqttPublishOutcome { kAccepted, kDenied, kNoAnswer };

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
  // Publishes one QoS 1 message and waits up to `timeout_s` for the broker's answer: what a
  // command checks before it starts, to fail fast when the broker's ACL denies the client its
  // topics (a login that is not the rig's name). Not connected now: queued as publish() does,
  // kNoAnswer at once.
  MqttPublishOutcome publish_confirmed(const std::string& topic, const std::string& payload, bool retain,
                                       double timeout_s);
  MqttStats stats() const;
  // Why the last connection attempt failed or the connection dropped ("" while it is fine).
  std::string last_error() const;
  // The last denial: "broker denied publishing to 'TOPIC': REASON" ("" while there was none).
  std::string last_denial() const;

  struct Impl;  // libmosquitto state (mqtt_publisher.cc)

 private:
  explicit MqttPublisher(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace gazeflow
