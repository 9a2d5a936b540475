#pragma once
// The Foxglove WebSocket protocol v1, server side, as far as vdr-viz speaks
// it: serverInfo, advertise and status (JSON text messages), message data
// (binary frames), and the client's subscribe and unsubscribe ops. Pure
// encoding and decoding: no sockets here.

#include <array>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

namespace vdr::viz {

// The WebSocket subprotocol a client must offer and the server echoes.
inline constexpr const char* kSubprotocol = "foxglove.websocket.v1";
// Byte 0 of a binary message data frame.
inline constexpr std::uint8_t kMessageDataOpcode = 0x01;
// Opcode, uint32 LE subscription id, uint64 LE timestamp (ns).
inline constexpr std::size_t kMessageDataHeaderBytes = 1 + 4 + 8;

// A client message that cannot be used; what() says what is wrong with it
// (and where, for JSON), and is sent back to the client in a status message.
class ProtocolError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// One advertised channel.
struct Channel {
  std::uint32_t id{0};
  std::string topic;                          // e.g. "/tf"
  std::string encoding{"json"};               // of the payloads
  std::string schema_name;                    // e.g. "foxglove.FrameTransforms"
  std::string schema;                         // the schema text (a JSON Schema document)
  std::string schema_encoding{"jsonschema"};  // of `schema`
};

enum class StatusLevel { kInfo = 0, kWarning = 1, kError = 2 };

// {"op":"serverInfo","name":...,"capabilities":[],
//  "metadata":{},"sessionId":...}
std::string server_info_message(const std::string& name, const std::string& session_id);
// {"op":"advertise","channels":[{"id","topic","encoding","schemaName","schema","schemaEncoding"}]}
std::string advertise_message(const std::vector<Channel>& channels);
// {"op":"status","level":L,"message":...}
std::string status_message(StatusLevel level, const std::string& message);

// The 13 header bytes of a message data frame; the payload follows them.
std::array<std::uint8_t, kMessageDataHeaderBytes> message_data_header(std::uint32_t subscription_id,
                                                                      std::uint64_t timestamp_ns);
// Header and payload in one buffer.
std::string message_data_frame(std::uint32_t subscription_id, std::uint64_t timestamp_ns,
                               std::string_view payload);

struct MessageData {
  std::uint32_t subscription_id{0};
  std::uint64_t timestamp_ns{0};
  std::string_view payload;  // points into the decoded frame
};
// Decodes a message data frame. Throws ProtocolError for a frame shorter
// than the header or with another opcode.
MessageData parse_message_data_frame(std::string_view frame);

struct Subscription {
  std::uint32_t id{0};          // chosen by the client
  std::uint32_t channel_id{0};  // from the advertise message
};
struct SubscribeOp {
  std::vector<Subscription> subscriptions;
};
struct UnsubscribeOp {
  std::vector<std::uint32_t> subscription_ids;
};
using ClientOp = std::variant<SubscribeOp, UnsubscribeOp>;

// Parses one text message of a client. Throws ProtocolError naming the
// problem: not JSON (with the byte offset), not an object, a missing or
// unsupported op, a missing field or one of the wrong type (by its path,
// e.g. "subscriptions[1].channelId"). Whether a channel or subscription id
// exists is the caller's business.
ClientOp parse_client_op(std::string_view text);

}  // namespace vdr::viz
