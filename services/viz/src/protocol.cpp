#include <vdr/viz/protocol.hpp>

#include <nlohmann/json.hpp>

#include <limits>

namespace vdr::viz {
namespace {

using nlohmann::json;

// The ops of the protocol a client may send that vdr-viz does not offer:
// it advertises no capability, so each gets a clear status instead of
// "unknown op".
constexpr std::array<const char*, 12> kUnsupportedOps{"advertise",
                                                      "unadvertise",
                                                      "getParameters",
                                                      "setParameters",
                                                      "subscribeParameterUpdates",
                                                      "unsubscribeParameterUpdates",
                                                      "subscribeConnectionGraph",
                                                      "unsubscribeConnectionGraph",
                                                      "fetchAsset",
                                                      "callService",
                                                      "serviceCallRequest",
                                                      "subscribeTime"};

std::uint32_t get_u32(const json& object, const char* key, const std::string& path) {
  const auto it = object.find(key);
  if (it == object.end()) throw ProtocolError(path + "." + key + ": missing");
  if (!it->is_number_integer() || it->get<std::int64_t>() < 0 ||
      it->get<std::int64_t>() > std::numeric_limits<std::uint32_t>::max()) {
    throw ProtocolError(path + "." + key + ": not an unsigned 32-bit integer (" + it->dump() + ")");
  }
  return static_cast<std::uint32_t>(it->get<std::int64_t>());
}

const json& get_array(const json& object, const char* key, const std::string& op) {
  const auto it = object.find(key);
  if (it == object.end()) throw ProtocolError(op + ": '" + key + "' missing");
  if (!it->is_array()) throw ProtocolError(op + ": '" + key + "' is not an array");
  return *it;
}

void put_u32_le(std::uint8_t* out, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) out[i] = static_cast<std::uint8_t>(v >> (8 * i));
}

void put_u64_le(std::uint8_t* out, std::uint64_t v) {
  for (int i = 0; i < 8; ++i) out[i] = static_cast<std::uint8_t>(v >> (8 * i));
}

}  // namespace

std::string server_info_message(const std::string& name, const std::string& session_id) {
  return json{{"op", "serverInfo"},
              {"name", name},
              // supportedEncodings is for client publishing and services (the
              // spec sets it only with those capabilities): none here.
              {"capabilities", json::array()},
              {"metadata", json::object()},
              {"sessionId", session_id}}
      .dump();
}

std::string advertise_message(const std::vector<Channel>& channels) {
  json list = json::array();
  for (const auto& c : channels) {
    list.push_back({{"id", c.id},
                    {"topic", c.topic},
                    {"encoding", c.encoding},
                    {"schemaName", c.schema_name},
                    {"schema", c.schema},
                    {"schemaEncoding", c.schema_encoding}});
  }
  return json{{"op", "advertise"}, {"channels", list}}.dump();
}

std::string status_message(StatusLevel level, const std::string& message) {
  // Invalid UTF-8 from a client may be quoted in `message`: replace it
  // rather than fail to report the error.
  return json{{"op", "status"}, {"level", static_cast<int>(level)}, {"message", message}}.dump(
      -1, ' ', false, json::error_handler_t::replace);
}

std::array<std::uint8_t, kMessageDataHeaderBytes> message_data_header(std::uint32_t subscription_id,
                                                                      std::uint64_t timestamp_ns) {
  std::array<std::uint8_t, kMessageDataHeaderBytes> h{};
  h[0] = kMessageDataOpcode;
  put_u32_le(h.data() + 1, subscription_id);
  put_u64_le(h.data() + 5, timestamp_ns);
  return h;
}

std::string message_data_frame(std::uint32_t subscription_id, std::uint64_t timestamp_ns,
                               std::string_view payload) {
  const auto h = message_data_header(subscription_id, timestamp_ns);
  std::string frame(h.begin(), h.end());
  frame.append(payload);
  return frame;
}

MessageData parse_message_data_frame(std::string_view frame) {
  if (frame.size() < kMessageDataHeaderBytes) {
    throw ProtocolError("message data frame of " + std::to_string(frame.size()) +
                        " bytes: shorter than its 13-byte header");
  }
  const auto byte = [&](std::size_t i) { return static_cast<std::uint8_t>(frame[i]); };
  if (byte(0) != kMessageDataOpcode) {
    throw ProtocolError("binary frame with opcode " + std::to_string(byte(0)) +
                        ", not message data (1)");
  }
  MessageData out;
  for (int i = 0; i < 4; ++i) out.subscription_id |= std::uint32_t{byte(1 + i)} << (8 * i);
  for (int i = 0; i < 8; ++i) out.timestamp_ns |= std::uint64_t{byte(5 + i)} << (8 * i);
  out.payload = frame.substr(kMessageDataHeaderBytes);
  return out;
}

ClientOp parse_client_op(std::string_view text) {
  json message;
  try {
    message = json::parse(text.begin(), text.end());
  } catch (const json::parse_error& e) {
    throw ProtocolError("not JSON: parse error at byte " + std::to_string(e.byte));
  } catch (const json::exception& e) {
    // A number beyond double's range ("id":1e400) is not a parse_error but
    // out_of_range; it escaped, and the connection stopped reading (found
    // again by tests/fuzz/fuzz_viz_ws.cpp).
    throw ProtocolError(std::string("not usable JSON: ") + e.what());
  }
  if (!message.is_object()) throw ProtocolError("not a JSON object");
  const auto op_it = message.find("op");
  if (op_it == message.end()) throw ProtocolError("no 'op' in the message");
  if (!op_it->is_string()) throw ProtocolError("'op' is not a string");
  const std::string op = op_it->get<std::string>();

  if (op == "subscribe") {
    SubscribeOp out;
    const json& list = get_array(message, "subscriptions", op);
    for (std::size_t i = 0; i < list.size(); ++i) {
      const std::string path = "subscribe: subscriptions[" + std::to_string(i) + "]";
      if (!list[i].is_object()) throw ProtocolError(path + ": not an object");
      out.subscriptions.push_back(
          {get_u32(list[i], "id", path), get_u32(list[i], "channelId", path)});
    }
    return out;
  }
  if (op == "unsubscribe") {
    UnsubscribeOp out;
    const json& list = get_array(message, "subscriptionIds", op);
    for (std::size_t i = 0; i < list.size(); ++i) {
      const json& v = list[i];
      if (!v.is_number_integer() || v.get<std::int64_t>() < 0 ||
          v.get<std::int64_t>() > std::numeric_limits<std::uint32_t>::max()) {
        throw ProtocolError("unsubscribe: subscriptionIds[" + std::to_string(i) +
                            "]: not an unsigned 32-bit integer (" + v.dump() + ")");
      }
      out.subscription_ids.push_back(static_cast<std::uint32_t>(v.get<std::int64_t>()));
    }
    return out;
  }
  for (const char* unsupported : kUnsupportedOps) {
    if (op == unsupported) {
      throw ProtocolError("op '" + op +
                          "' is not supported: this server advertises no capabilities");
    }
  }
  throw ProtocolError("unknown op '" + op + "'");
}

}  // namespace vdr::viz
