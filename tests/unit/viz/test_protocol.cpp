// The Foxglove WebSocket protocol as vdr-viz speaks it: the server's JSON
// messages, the binary message data frame byte by byte, and the client ops
// with the errors a bad one gets.

#include <vdr/viz/protocol.hpp>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <string>

namespace vdr::viz {
namespace {

using nlohmann::json;

std::string error_of(const std::string& text) {
  try {
    parse_client_op(text);
  } catch (const ProtocolError& e) {
    return e.what();
  }
  return "";
}

// supportedEncodings belongs to client publishing and services; with no
// capability declared the spec has no place for it.
TEST(VizProtocol, ServerInfoNamesTheServerWithoutCapabilitiesOrEncodings) {
  const json dut = json::parse(server_info_message("vdr-viz", "s-42"));
  EXPECT_EQ(dut["op"], "serverInfo");
  EXPECT_EQ(dut["name"], "vdr-viz");
  EXPECT_EQ(dut["capabilities"], json::array());
  EXPECT_FALSE(dut.contains("supportedEncodings")) << dut.dump();
  EXPECT_EQ(dut["metadata"], json::object());
  EXPECT_EQ(dut["sessionId"], "s-42");
}

TEST(VizProtocol, AdvertiseListsEveryChannelWithItsSchema) {
  Channel a;
  a.id = 1;
  a.topic = "/tf";
  a.schema_name = "foxglove.FrameTransforms";
  a.schema = R"({"type":"object"})";
  Channel b = a;
  b.id = 7;
  b.topic = "/vdr/grasp_event";
  const json dut = json::parse(advertise_message({a, b}));
  EXPECT_EQ(dut["op"], "advertise");
  ASSERT_EQ(dut["channels"].size(), 2u);
  const json& c = dut["channels"][1];
  EXPECT_EQ(c["id"], 7);
  EXPECT_EQ(c["topic"], "/vdr/grasp_event");
  EXPECT_EQ(c["encoding"], "json");
  EXPECT_EQ(c["schemaName"], "foxglove.FrameTransforms");
  EXPECT_EQ(c["schema"], R"({"type":"object"})");
  EXPECT_EQ(c["schemaEncoding"], "jsonschema");
}

TEST(VizProtocol, StatusCarriesLevelAndMessageEvenWithInvalidUtf8) {
  const json dut = json::parse(status_message(StatusLevel::kError, "unknown op '\xff'"));
  EXPECT_EQ(dut["op"], "status");
  EXPECT_EQ(dut["level"], 2);
  EXPECT_NE(dut["message"].get<std::string>().find("unknown op"), std::string::npos);
}

TEST(VizProtocol, MessageDataFrameIsOpcodeThenLittleEndianIdAndTimestamp) {
  const std::string dut = message_data_frame(0x04030201u, 0x0102030405060708ull, "{}");
  const std::string expected("\x01\x01\x02\x03\x04\x08\x07\x06\x05\x04\x03\x02\x01{}", 15);
  EXPECT_EQ(dut, expected);
  const auto header = message_data_header(0x04030201u, 0x0102030405060708ull);
  EXPECT_EQ(std::string(header.begin(), header.end()), expected.substr(0, 13));
}

TEST(VizProtocol, MessageDataFrameRoundTrips) {
  const std::string frame = message_data_frame(17, 1'700'000'000'123'456'789ull, R"({"a":1})");
  const MessageData dut = parse_message_data_frame(frame);
  EXPECT_EQ(dut.subscription_id, 17u);
  EXPECT_EQ(dut.timestamp_ns, 1'700'000'000'123'456'789ull);
  EXPECT_EQ(dut.payload, R"({"a":1})");
}

TEST(VizProtocol, ShortOrForeignBinaryFramesAreRefused) {
  EXPECT_THROW(parse_message_data_frame(std::string("\x01\x00\x00", 3)), ProtocolError);
  std::string other = message_data_frame(1, 2, "x");
  other[0] = 0x02;
  try {
    parse_message_data_frame(other);
    FAIL() << "accepted opcode 2";
  } catch (const ProtocolError& e) {
    EXPECT_NE(std::string(e.what()).find("opcode 2"), std::string::npos) << e.what();
  }
}

TEST(VizProtocol, SubscribeAndUnsubscribeParse) {
  const ClientOp sub = parse_client_op(
      R"({"op":"subscribe","subscriptions":[{"id":0,"channelId":3},{"id":9,"channelId":1}]})");
  ASSERT_TRUE(std::holds_alternative<SubscribeOp>(sub));
  const auto& s = std::get<SubscribeOp>(sub).subscriptions;
  ASSERT_EQ(s.size(), 2u);
  EXPECT_EQ(s[0].id, 0u);
  EXPECT_EQ(s[0].channel_id, 3u);
  EXPECT_EQ(s[1].id, 9u);
  EXPECT_EQ(s[1].channel_id, 1u);

  const ClientOp unsub = parse_client_op(R"({"op":"unsubscribe","subscriptionIds":[9,0]})");
  ASSERT_TRUE(std::holds_alternative<UnsubscribeOp>(unsub));
  EXPECT_EQ(std::get<UnsubscribeOp>(unsub).subscription_ids, (std::vector<std::uint32_t>{9, 0}));
}

TEST(VizProtocol, BadClientMessagesGetErrorsThatSayWhatIsWrong) {
  EXPECT_NE(error_of("{\"op\":").find("not JSON: parse error at byte"), std::string::npos);
  EXPECT_EQ(error_of("[1,2]"), "not a JSON object");
  EXPECT_EQ(error_of("{}"), "no 'op' in the message");
  EXPECT_EQ(error_of(R"({"op":5})"), "'op' is not a string");
  EXPECT_EQ(error_of(R"({"op":"dance"})"), "unknown op 'dance'");
  EXPECT_NE(error_of(R"({"op":"getParameters","parameterNames":[]})").find("not supported"),
            std::string::npos);
  EXPECT_EQ(error_of(R"({"op":"subscribe"})"), "subscribe: 'subscriptions' missing");
  EXPECT_EQ(error_of(R"({"op":"subscribe","subscriptions":{}})"),
            "subscribe: 'subscriptions' is not an array");
  EXPECT_EQ(error_of(R"({"op":"subscribe","subscriptions":[5]})"),
            "subscribe: subscriptions[0]: not an object");
  EXPECT_EQ(error_of(R"({"op":"subscribe","subscriptions":[{"id":1,"channelId":2},{"id":2}]})"),
            "subscribe: subscriptions[1].channelId: missing");
  EXPECT_NE(error_of(R"({"op":"subscribe","subscriptions":[{"id":-1,"channelId":2}]})")
                .find("subscriptions[0].id: not an unsigned 32-bit integer"),
            std::string::npos);
  EXPECT_NE(error_of(R"({"op":"subscribe","subscriptions":[{"id":1,"channelId":"2"}]})")
                .find("channelId: not an unsigned 32-bit integer"),
            std::string::npos);
  EXPECT_NE(error_of(R"({"op":"subscribe","subscriptions":[{"id":4294967296,"channelId":2}]})")
                .find("not an unsigned 32-bit integer"),
            std::string::npos);
  EXPECT_NE(error_of(R"({"op":"subscribe","subscriptions":[{"id":1.5,"channelId":2}]})")
                .find("not an unsigned 32-bit integer"),
            std::string::npos);
  EXPECT_EQ(error_of(R"({"op":"unsubscribe","subscriptionIds":"1"})"),
            "unsubscribe: 'subscriptionIds' is not an array");
  EXPECT_NE(error_of(R"({"op":"unsubscribe","subscriptionIds":[1,null]})")
                .find("subscriptionIds[1]: not an unsigned 32-bit integer"),
            std::string::npos);
}

}  // namespace
}  // namespace vdr::viz
