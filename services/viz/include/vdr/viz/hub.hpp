#pragma once
// Where the DDS side hands samples to the WebSocket clients, without ever
// waiting for a client. Each client has its own bounded queue: the latest
// frame per channel waits there (a newer one replaces it), except on event
// channels, whose frames all queue; beyond the queue limit the oldest frame
// is dropped and counted for that client alone. A sender takes whatever
// waits, one round at a time, at the rate it chooses (see Server). No
// sockets and no I/O here: every call holds one mutex briefly.

#include <vdr/viz/protocol.hpp>

#include <cstdint>
#include <deque>
#include <map>
#include <memory>
#include <mutex>
#include <stdexcept>
#include <string>
#include <vector>

namespace vdr::viz {

// A subscribe or unsubscribe that cannot be done; what() names the channel
// or subscription id and why.
class HubError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct HubChannel {
  Channel channel;
  // false: every frame is queued (events); true: a newer frame replaces the
  // one still waiting.
  bool coalesce{true};
  // true: the last frame is kept and queued to each new subscriber at once.
  bool latched{false};
};

// One frame waiting for (or being sent to) one client.
struct OutgoingFrame {
  std::uint32_t channel_id{0};
  std::uint32_t subscription_id{0};
  std::uint64_t timestamp_ns{0};  // the sample's source stamp
  // One payload is shared by every client's queue and the latched slot;
  // it lives until the last of them has sent or dropped it.
  std::shared_ptr<const std::string> payload;
};

// A bounded queue of one client. Not thread-safe (the Hub locks it).
class ClientQueue {
 public:
  // `limit`: frames that may wait, >= 1; throws std::invalid_argument.
  explicit ClientQueue(std::size_t limit);

  // Appends `frame`. With `coalesce`, a waiting frame of the same channel is
  // removed first (counted in replaced()). Then, beyond the limit, the
  // oldest frame is removed (counted in dropped()).
  void push(OutgoingFrame frame, bool coalesce);
  // Moves every waiting frame, oldest first, to the back of `out`; returns how many.
  std::size_t take_all(std::vector<OutgoingFrame>& out);
  // Removes the waiting frames of one channel (after an unsubscribe); not counted as dropped.
  void discard_channel(std::uint32_t channel_id);

  std::size_t size() const { return frames_.size(); }
  std::size_t limit() const { return limit_; }
  std::uint64_t pushed() const { return pushed_; }
  std::uint64_t replaced() const { return replaced_; }
  std::uint64_t dropped() const { return dropped_; }

 private:
  std::size_t limit_;
  std::deque<OutgoingFrame> frames_;  // oldest first; size() <= limit_
  std::uint64_t pushed_{0};
  std::uint64_t replaced_{0};  // superseded by a newer frame of the same channel
  std::uint64_t dropped_{0};   // removed because the queue was full
};

struct ClientStats {
  std::uint64_t id{0};
  std::string remote;  // "address:port" of the peer
  std::size_t subscriptions{0};
  std::size_t queued{0};  // frames waiting now
  std::uint64_t pushed{0};
  std::uint64_t replaced{0};
  std::uint64_t dropped{0};
  std::uint64_t rounds{0};  // take_round() calls that returned frames
  std::uint64_t sent_frames{0};
  std::uint64_t sent_bytes{0};
};

// Sums over every client since the start, including those that left.
struct HubTotals {
  std::uint64_t clients{0};
  std::uint64_t published{0};  // publish() calls
  std::uint64_t replaced{0};
  std::uint64_t dropped{0};
  std::uint64_t sent_frames{0};
};

// Thread-safe: publish() runs on DDS threads, the rest on the server's.
class Hub {
 public:
  // Channel ids must be unique; `queue_limit` >= 1 (frames per client).
  // Throws std::invalid_argument.
  Hub(std::vector<HubChannel> channels, std::size_t queue_limit);

  const std::vector<HubChannel>& channels() const { return channels_; }
  std::size_t queue_limit() const { return queue_limit_; }

  // Returns the new client's id.
  std::uint64_t add_client(const std::string& remote);
  // Forgets the client and its queue; unknown ids are ignored.
  void remove_client(std::uint64_t client);

  // Throws HubError for an unknown client or channel, a subscription id the
  // client already uses, or a channel it is already subscribed to. The
  // latched frame of the channel, if any, is queued at once.
  void subscribe(std::uint64_t client, std::uint32_t subscription_id, std::uint32_t channel_id);
  // Throws HubError for an unknown client or subscription id.
  void unsubscribe(std::uint64_t client, std::uint32_t subscription_id);

  // Whether a frame of this channel would go anywhere now: some client is
  // subscribed, or the channel is latched. Lets callers skip building it.
  bool wanted(std::uint32_t channel_id) const;
  // Hands one frame to every subscriber of the channel (and keeps it, when
  // latched). Unknown channels throw std::invalid_argument.
  void publish(std::uint32_t channel_id, std::uint64_t timestamp_ns, std::string payload);

  // Moves every frame waiting for `client` to `out` (one sending round).
  std::size_t take_round(std::uint64_t client, std::vector<OutgoingFrame>& out);
  // The sender reports frames that reached the socket.
  void record_sent(std::uint64_t client, std::size_t frames, std::size_t bytes);

  std::vector<ClientStats> stats() const;
  HubTotals totals() const;

 private:
  struct Client {
    explicit Client(std::size_t limit) : queue(limit) {}
    std::string remote;
    ClientQueue queue;
    std::map<std::uint32_t, std::uint32_t> channel_by_subscription;
    std::map<std::uint32_t, std::uint32_t> subscription_by_channel;
    std::uint64_t rounds{0};
    std::uint64_t sent_frames{0};
    std::uint64_t sent_bytes{0};
  };
  struct ChannelState {
    const HubChannel* spec{nullptr};
    int subscribers{0};
    OutgoingFrame latched;  // payload non-null once a frame was published on a latched channel
  };

  ChannelState& channel_state(std::uint32_t channel_id);
  const ChannelState& channel_state(std::uint32_t channel_id) const;
  Client& client_ref(std::uint64_t client);

  const std::vector<HubChannel> channels_;
  const std::size_t queue_limit_;
  mutable std::mutex mutex_;                              // guards everything below
  std::map<std::uint32_t, ChannelState> channel_states_;  // one per channel, fixed keys
  std::map<std::uint64_t, Client> clients_;
  std::uint64_t next_client_id_{1};
  HubTotals totals_;  // replaced/dropped/sent of removed clients; live ones are added in totals()
};

}  // namespace vdr::viz
