// MqttPublisher against a real Mosquitto broker on a loopback port: order and retained status,
// a refused password named in the error, no QoS 1 message lost across a broker restart, the
// lab ACL's denials counted and named, and a bounded queue while no broker is there.
#include "host/live/mqtt_publisher.h"

#include <gtest/gtest.h>
#include <mosquitto.h>

#include <algorithm>
#include <chrono>
#include <condition_variable>
#include <fstream>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

#include "tests/host/live/mosquitto_broker.h"
#include "tests/host/live/mqtt_subscriber.h"

namespace gazeflow {
namespace {

using testing::MosquittoBroker;
using testing::Received;
using testing::Subscriber;

constexpr const char* kUser = testing::kSubscriberUser;
constexpr const char* kPassword = testing::kSubscriberPassword;

std::vector<std::pair<std::string, std::string>> one_user() { return {{kUser, kPassword}}; }

std::string credentials(const std::string& dir, const std::string& user, const std::string& password) {
  const std::string path = dir + "/credentials-" + user;
  std::ofstream(path) << user << ":" << password << "\n";
  return path;
}

MqttOptions options_for(const MosquittoBroker& b, const std::string& password = kPassword,
                        const std::string& user = kUser) {
  MqttOptions o;
  EXPECT_TRUE(parse_mqtt_url("mqtt://127.0.0.1:" + std::to_string(b.port()), &o).ok());
  o.credentials_file = credentials(b.dir(), user, password);
  o.reconnect_min_s = 1;
  o.reconnect_max_s = 1;
  return o;
}

// The numbered payloads "0".."n-1" of `topic`, each seen at least once, first sightings in order.
void expect_all_in_order(const std::vector<Received>& got, const std::string& topic, int n) {
  int next = 0;
  for (const auto& m : got) {
    if (m.topic != topic) continue;
    const int k = std::stoi(m.payload);
    if (k == next) ++next;
    else EXPECT_LT(k, next) << "message " << k << " arrived before " << next;  // a resend only
  }
  EXPECT_EQ(next, n) << "messages of " << topic << " missing from " << next;
}

auto count_of(const std::string& topic, int n) {
  return [topic, n](const std::vector<Received>& v) {
    int c = 0;
    for (const auto& m : v) c += m.topic == topic;
    return c >= n;
  };
}

TEST(MqttUrl, ParsesHostPortAndScheme) {
  MqttOptions o;
  ASSERT_TRUE(parse_mqtt_url("mqtt://broker.lab:1999", &o).ok());
  EXPECT_EQ(o.host, "broker.lab");
  EXPECT_EQ(o.port, 1999);
  EXPECT_FALSE(o.tls);
  ASSERT_TRUE(parse_mqtt_url("mqtts://10.0.0.2", &o).ok());
  EXPECT_EQ(o.port, 8883);
  EXPECT_TRUE(o.tls);
  for (const char* bad : {"http://x", "mqtt://", "mqtt://h:0", "mqtt://h:70000", "mqtt://h:12a", "mqtt://h/p"}) {
    const Status s = parse_mqtt_url(bad, &o);
    EXPECT_FALSE(s.ok()) << bad;
    EXPECT_NE(s.message().find(bad), std::string::npos) << s.message();
  }
}

TEST(MqttPublisher, BadCredentialsFileIsNamed) {
  MqttOptions o;
  o.credentials_file = "/nonexistent/gazeflow-credentials";
  std::unique_ptr<MqttPublisher> p;
  Status s = MqttPublisher::Create(o, &p);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find("/nonexistent/gazeflow-credentials"), std::string::npos) << s.message();
  const std::string path = ::testing::TempDir() + "/gazeflow-bad-credentials";
  std::ofstream(path) << "no colon here\n";
  o.credentials_file = path;
  s = MqttPublisher::Create(o, &p);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find("username:password"), std::string::npos) << s.message();
}

TEST(MqttPublisher, DeliversInOrderAndRetainsTheStatus) {
  MosquittoBroker broker(one_user());
  ASSERT_TRUE(broker.start().ok());
  Subscriber sub(broker.port());
  ASSERT_TRUE(sub.wait_subscribed());
  std::unique_ptr<MqttPublisher> pub;
  ASSERT_TRUE(MqttPublisher::Create(options_for(broker), &pub).ok());
  constexpr int kN = 300;
  for (int i = 0; i < kN; ++i) ASSERT_TRUE(pub->publish("gazeflow/rig1/event", std::to_string(i), 1, false).ok());
  ASSERT_TRUE(pub->publish("gazeflow/rig1/status", "{\"state\":\"tracking\"}", 1, true).ok());
  EXPECT_TRUE(pub->flush(15)) << pub->last_error();
  // Wait for the last number rather than a count: a redelivered duplicate may come too.
  expect_all_in_order(sub.wait_for([](const std::vector<Received>& v) {
                        return !v.empty() && std::any_of(v.begin(), v.end(), [](const Received& m) {
                          return m.topic == "gazeflow/rig1/event" && m.payload == std::to_string(kN - 1);
                        });
                      }),
                      "gazeflow/rig1/event", kN);
  const MqttStats st = pub->stats();
  EXPECT_EQ(st.published, kN + 1);
  EXPECT_EQ(st.delivered, kN + 1);
  EXPECT_EQ(st.dropped_overflow + st.dropped_offline, 0);
  EXPECT_EQ(st.denied, 0);
  EXPECT_TRUE(st.connected);
  EXPECT_EQ(pub->last_error(), "");

  // A subscriber arriving later gets the retained status at once.
  Subscriber late(broker.port());
  const auto got = late.wait_for(count_of("gazeflow/rig1/status", 1));
  ASSERT_FALSE(got.empty());
  EXPECT_EQ(got[0].topic, "gazeflow/rig1/status");
  EXPECT_EQ(got[0].payload, "{\"state\":\"tracking\"}");
  EXPECT_TRUE(got[0].retain);
}

TEST(MqttPublisher, WrongPasswordIsRefusedAndSaysSo) {
  MosquittoBroker broker(one_user());
  ASSERT_TRUE(broker.start().ok());
  Subscriber sub(broker.port());
  ASSERT_TRUE(sub.wait_subscribed());
  std::unique_ptr<MqttPublisher> pub;
  ASSERT_TRUE(MqttPublisher::Create(options_for(broker, "wrong"), &pub).ok());
  for (int i = 0; i < 5; ++i) ASSERT_TRUE(pub->publish("gazeflow/rig1/event", std::to_string(i), 1, false).ok());
  EXPECT_FALSE(pub->flush(3));
  EXPECT_NE(pub->last_error().find("broker refused the connection: Not authorized"), std::string::npos)
      << pub->last_error();
  const MqttStats st = pub->stats();
  EXPECT_FALSE(st.connected);
  EXPECT_EQ(st.connects, 0);
  EXPECT_EQ(st.queued, 5);
  EXPECT_TRUE(sub.wait_for(count_of("gazeflow/rig1/event", 1), 0.5).empty());
}

TEST(MqttPublisher, NoQueuedMessageIsLostAcrossABrokerRestart) {
  MosquittoBroker broker(one_user());
  ASSERT_TRUE(broker.start().ok());
  auto sub = std::make_unique<Subscriber>(broker.port(), "gazeflow-test-durable");
  ASSERT_TRUE(sub->wait_subscribed());
  std::unique_ptr<MqttPublisher> pub;
  ASSERT_TRUE(MqttPublisher::Create(options_for(broker), &pub).ok());
  for (int i = 0; i < 50; ++i) ASSERT_TRUE(pub->publish("gazeflow/rig1/event", std::to_string(i), 1, false).ok());
  ASSERT_TRUE(pub->flush(15)) << pub->last_error();

  broker.stop();  // the subscriber's durable session is saved; its client is gone meanwhile
  sub.reset();
  for (int k = 0; k < 500 && pub->stats().connected; ++k)
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  ASSERT_FALSE(pub->stats().connected) << "the publisher did not notice the broker go";
  for (int i = 50; i < 100; ++i) {
    ASSERT_TRUE(pub->publish("gazeflow/rig1/event", std::to_string(i), 1, false).ok());
    ASSERT_TRUE(pub->publish("gazeflow/rig1/pose", std::to_string(i), 0, false).ok());
  }
  MqttStats st = pub->stats();
  EXPECT_EQ(st.queued, 50);
  EXPECT_EQ(st.dropped_offline, 50);  // poses: the local poses.csv keeps them
  EXPECT_NE(pub->last_error().find("connection to the broker lost"), std::string::npos) << pub->last_error();

  ASSERT_TRUE(broker.start().ok());
  EXPECT_TRUE(pub->flush(20)) << pub->last_error();
  st = pub->stats();
  EXPECT_TRUE(st.connected);
  EXPECT_GE(st.connects, 2);
  EXPECT_EQ(st.queued, 0);
  EXPECT_EQ(st.dropped_overflow, 0);
  Subscriber back(broker.port(), "gazeflow-test-durable");
  // The first 50 reached the first subscriber; the rest wait in its durable session. At least
  // once: a redelivered duplicate may come too, so wait for the numbers, not a count.
  auto reached = [](const std::vector<Received>& v) {
    int next = 50;
    for (const auto& m : v)
      if (m.topic == "gazeflow/rig1/event" && std::stoi(m.payload) == next) ++next;
    return next;
  };
  const int next = reached(back.wait_for([&](const std::vector<Received>& v) { return reached(v) == 100; }));
  EXPECT_EQ(next, 100) << "events lost across the restart from " << next;
}

// Lines a publisher logs (its first denial of each topic), collected for a test.
struct LogLines {
  std::mutex mutex;
  std::vector<std::string> lines;
  std::function<void(const std::string&)> sink() {
    return [this](const std::string& l) {
      std::lock_guard<std::mutex> lock(mutex);
      lines.push_back(l);
    };
  }
  std::vector<std::string> get() {
    std::lock_guard<std::mutex> lock(mutex);
    return lines;
  }
};

// The documented lab ACL (docs/examples/mosquitto.acl): a rig publishes only under its own
// topic, and the instructor reads every rig. What the broker denies is counted, not delivered.
TEST(MqttPublisher, LabAclKeepsEachRigUnderItsOwnTopic) {
  MosquittoBroker broker({{"rig1", "p1"}, {"rig2", "p2"}, {"instructor", "pi"}},
                         std::string(GAZEFLOW_SOURCE_DIR) + "/docs/examples/mosquitto.acl");
  ASSERT_TRUE(broker.start().ok());
  Subscriber instructor(broker.port(), "", "instructor", "pi");
  ASSERT_TRUE(instructor.wait_subscribed());
  std::unique_ptr<MqttPublisher> rig1, rig2;
  ASSERT_TRUE(MqttPublisher::Create(options_for(broker, "p1", "rig1"), &rig1).ok());
  ASSERT_TRUE(MqttPublisher::Create(options_for(broker, "p2", "rig2"), &rig2).ok());
  ASSERT_TRUE(rig1->publish("gazeflow/rig2/event", "forged", 1, false).ok());  // not its topic
  ASSERT_TRUE(rig1->publish("gazeflow/rig1/event", "1", 1, false).ok());
  ASSERT_TRUE(rig2->publish("gazeflow/rig2/event", "2", 1, false).ok());
  // flush: every message has the broker's answer, so a forged one was denied, not in transit.
  EXPECT_TRUE(rig1->flush(15)) << rig1->last_error();
  EXPECT_TRUE(rig2->flush(15)) << rig2->last_error();
  EXPECT_EQ(rig1->stats().denied, 1);
  EXPECT_EQ(rig1->stats().delivered, 1);
  EXPECT_EQ(rig2->stats().denied, 0);
  EXPECT_EQ(rig1->last_denial(), "broker denied publishing to 'gazeflow/rig2/event': Not authorized");
  EXPECT_EQ(rig2->last_denial(), "");
  const auto all = instructor.wait_for([](const std::vector<Received>& v) { return v.size() >= 2; });
  ASSERT_EQ(all.size(), 2u);
  for (const auto& m : all) EXPECT_NE(m.payload, "forged") << m.topic;
  // The instructor may not publish at all.
  std::unique_ptr<MqttPublisher> page;
  ASSERT_TRUE(MqttPublisher::Create(options_for(broker, "pi", "instructor"), &page).ok());
  ASSERT_TRUE(page->publish("gazeflow/rig1/event", "from-page", 1, false).ok());
  EXPECT_TRUE(page->flush(15));
  EXPECT_EQ(page->stats().denied, 1);
  EXPECT_EQ(page->stats().delivered, 0);
  // A denied message is answered, never forwarded: the instructor still has the two.
  EXPECT_EQ(instructor.wait_for([](const std::vector<Received>&) { return true; }, 0).size(), 2u);
}

// A rig whose name is not its login (cab1 logged in as rig1) may publish nothing under the lab
// ACL: the broker denies each message. Its first status says so at once, every denied message
// is counted, and each topic is logged once with the broker's reason: never a silent success.
TEST(MqttPublisher, ARigNamedUnlikeItsLoginIsDeniedEveryMessageAndCountsThem) {
  MosquittoBroker broker({{"rig1", "p1"}, {"instructor", "pi"}},
                         std::string(GAZEFLOW_SOURCE_DIR) + "/docs/examples/mosquitto.acl");
  ASSERT_TRUE(broker.start().ok());
  Subscriber instructor(broker.port(), "", "instructor", "pi");
  ASSERT_TRUE(instructor.wait_subscribed());
  LogLines log;
  MqttOptions o = options_for(broker, "p1", "rig1");
  o.log = log.sink();
  std::unique_ptr<MqttPublisher> cab1;
  ASSERT_TRUE(MqttPublisher::Create(o, &cab1).ok());
  ASSERT_EQ(cab1->wait_connected(10), MqttConnectOutcome::kConnected) << cab1->last_error();
  EXPECT_EQ(cab1->publish_confirmed("gazeflow/cab1/status", "{\"state\":\"starting\"}", true, 10),
            MqttPublishOutcome::kDenied);
  EXPECT_EQ(cab1->last_denial(), "broker denied publishing to 'gazeflow/cab1/status': Not authorized");
  constexpr int kEvents = 20;
  for (int i = 0; i < kEvents; ++i)
    ASSERT_TRUE(cab1->publish("gazeflow/cab1/event", std::to_string(i), 1, false).ok());
  ASSERT_TRUE(cab1->flush(15)) << cab1->last_error();
  const MqttStats st = cab1->stats();
  EXPECT_EQ(st.denied, kEvents + 1);
  EXPECT_EQ(st.delivered, 0);
  EXPECT_EQ(st.queued, 0);
  EXPECT_TRUE(st.connected);  // a denial is an answer, not a lost connection
  EXPECT_EQ(cab1->last_error(), "");
  const std::vector<std::string> expected{
      "broker denied publishing to 'gazeflow/cab1/status': Not authorized",
      "broker denied publishing to 'gazeflow/cab1/event': Not authorized"};
  EXPECT_EQ(log.get(), expected);

  // The same login under its own name is accepted, and the instructor gets only that.
  EXPECT_EQ(cab1->publish_confirmed("gazeflow/rig1/status", "{\"state\":\"running\"}", true, 10),
            MqttPublishOutcome::kAccepted);
  const auto got = instructor.wait_for([](const std::vector<Received>& v) { return !v.empty(); });
  ASSERT_EQ(got.size(), 1u);
  EXPECT_EQ(got[0].topic, "gazeflow/rig1/status");
  EXPECT_EQ(cab1->stats().denied, kEvents + 1);
}

// Not connected: publish_confirmed queues the message as publish() does and answers at once.
TEST(MqttPublisher, ConfirmedPublishWithoutABrokerHasNoAnswer) {
  MqttOptions o;
  ASSERT_TRUE(parse_mqtt_url("mqtt://127.0.0.1:" + std::to_string(testing::free_loopback_port()), &o).ok());
  std::unique_ptr<MqttPublisher> pub;
  ASSERT_TRUE(MqttPublisher::Create(o, &pub).ok());
  EXPECT_EQ(pub->publish_confirmed("gazeflow/rig1/status", "{}", true, 30), MqttPublishOutcome::kNoAnswer);
  EXPECT_EQ(pub->stats().queued, 1);
  EXPECT_EQ(pub->stats().denied, 0);
}

TEST(MqttPublisher, QueueIsBoundedWhileNoBrokerIsThere) {
  MqttOptions o;
  ASSERT_TRUE(parse_mqtt_url("mqtt://127.0.0.1:" + std::to_string(testing::free_loopback_port()), &o).ok());
  o.max_queued = 10;
  std::unique_ptr<MqttPublisher> pub;
  ASSERT_TRUE(MqttPublisher::Create(o, &pub).ok());
  for (int i = 0; i < 15; ++i) ASSERT_TRUE(pub->publish("gazeflow/rig1/event", std::to_string(i), 1, false).ok());
  ASSERT_TRUE(pub->publish("gazeflow/rig1/pose", "x", 0, false).ok());
  const MqttStats st = pub->stats();
  EXPECT_EQ(st.queued, 10);
  EXPECT_EQ(st.dropped_overflow, 5);
  EXPECT_EQ(st.dropped_offline, 1);
  EXPECT_FALSE(st.connected);
  EXPECT_FALSE(pub->publish("gazeflow/#", "x", 1, false).ok());  // wildcards are not topics
  EXPECT_FALSE(pub->publish("gazeflow/rig1/event", "x", 2, false).ok());
}

}  // namespace
}  // namespace gazeflow
