// The viewer's WebSocket client messages (vdr-viz, Foxglove protocol v1): a
// text message through parse_client_op and then, as the server does, each
// subscribe and unsubscribe applied to a hub with the viewer's kind of
// channels; the same bytes as a binary message data frame. No sockets.

#include "fuzz_support.hpp"

#include <vdr/viz/hub.hpp>
#include <vdr/viz/protocol.hpp>

#include <variant>

namespace {

vdr::viz::Hub make_hub() {
  std::vector<vdr::viz::HubChannel> channels;
  for (std::uint32_t id = 1; id <= 4; ++id) {
    vdr::viz::HubChannel channel;
    channel.channel.id = id;
    channel.channel.topic = "/topic" + std::to_string(id);
    channel.latched = id == 1;
    channel.coalesce = id != 2;
    channels.push_back(channel);
  }
  return vdr::viz::Hub(std::move(channels), 8);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static vdr::viz::Hub hub = make_hub();
  static const bool latched = [] {
    hub.publish(1, 1, "{\"latched\":true}");
    return true;
  }();
  (void)latched;
  const std::string text = vdr::fuzz::text_of(data, size);
  try {
    (void)vdr::viz::parse_message_data_frame(text);
  } catch (const vdr::viz::ProtocolError&) {
  }
  vdr::viz::ClientOp op;
  try {
    op = vdr::viz::parse_client_op(text);
  } catch (const vdr::viz::ProtocolError& e) {
    (void)vdr::viz::status_message(vdr::viz::StatusLevel::kError, e.what());
    return 0;
  }
  const std::uint64_t client = hub.add_client("127.0.0.1:1");
  if (const auto* sub = std::get_if<vdr::viz::SubscribeOp>(&op)) {
    for (const auto& s : sub->subscriptions) {
      try {
        hub.subscribe(client, s.id, s.channel_id);
      } catch (const vdr::viz::HubError& e) {
        (void)vdr::viz::status_message(vdr::viz::StatusLevel::kError, e.what());
      }
    }
    hub.publish(2, 2, "{}");
  } else if (const auto* unsub = std::get_if<vdr::viz::UnsubscribeOp>(&op)) {
    for (const auto id : unsub->subscription_ids) {
      try {
        hub.unsubscribe(client, id);
      } catch (const vdr::viz::HubError& e) {
        (void)vdr::viz::status_message(vdr::viz::StatusLevel::kError, e.what());
      }
    }
  }
  std::vector<vdr::viz::OutgoingFrame> round;
  hub.take_round(client, round);
  hub.remove_client(client);
  return 0;
}
