#include <vdr/viz/hub.hpp>

#include <algorithm>

namespace vdr::viz {

ClientQueue::ClientQueue(std::size_t limit) : limit_(limit) {
  if (limit_ == 0) throw std::invalid_argument("client queue limit must be at least 1 frame");
}

void ClientQueue::push(OutgoingFrame frame, bool coalesce) {
  ++pushed_;
  if (coalesce) {
    const auto same = std::find_if(frames_.begin(), frames_.end(), [&](const OutgoingFrame& f) {
      return f.channel_id == frame.channel_id;
    });
    // The newest frame goes to the back either way, so that "oldest first"
    // always means "stalest first" when the queue overflows.
    if (same != frames_.end()) {
      frames_.erase(same);
      ++replaced_;
    }
  }
  frames_.push_back(std::move(frame));
  while (frames_.size() > limit_) {
    frames_.pop_front();
    ++dropped_;
  }
}

std::size_t ClientQueue::take_all(std::vector<OutgoingFrame>& out) {
  const std::size_t n = frames_.size();
  for (auto& f : frames_) out.push_back(std::move(f));
  frames_.clear();
  return n;
}

void ClientQueue::discard_channel(std::uint32_t channel_id) {
  frames_.erase(std::remove_if(frames_.begin(), frames_.end(),
                               [&](const OutgoingFrame& f) { return f.channel_id == channel_id; }),
                frames_.end());
}

Hub::Hub(std::vector<HubChannel> channels, std::size_t queue_limit)
    : channels_(std::move(channels)), queue_limit_(queue_limit) {
  if (queue_limit_ == 0) throw std::invalid_argument("queue limit must be at least 1 frame");
  for (const auto& c : channels_) {
    auto [it, fresh] = channel_states_.try_emplace(c.channel.id);
    if (!fresh) {
      throw std::invalid_argument("channel id " + std::to_string(c.channel.id) + " of '" +
                                  c.channel.topic + "' is used twice");
    }
    it->second.spec = &c;
  }
}

Hub::ChannelState& Hub::channel_state(std::uint32_t channel_id) {
  const auto it = channel_states_.find(channel_id);
  if (it == channel_states_.end()) throw HubError("unknown channel " + std::to_string(channel_id));
  return it->second;
}

const Hub::ChannelState& Hub::channel_state(std::uint32_t channel_id) const {
  const auto it = channel_states_.find(channel_id);
  if (it == channel_states_.end()) throw HubError("unknown channel " + std::to_string(channel_id));
  return it->second;
}

Hub::Client& Hub::client_ref(std::uint64_t client) {
  const auto it = clients_.find(client);
  if (it == clients_.end()) throw HubError("unknown client " + std::to_string(client));
  return it->second;
}

std::uint64_t Hub::add_client(const std::string& remote) {
  std::lock_guard<std::mutex> lock(mutex_);
  const std::uint64_t id = next_client_id_++;
  auto& c = clients_.emplace(id, Client(queue_limit_)).first->second;
  c.remote = remote;
  ++totals_.clients;
  return id;
}

void Hub::remove_client(std::uint64_t client) {
  std::lock_guard<std::mutex> lock(mutex_);
  const auto it = clients_.find(client);
  if (it == clients_.end()) return;
  for (const auto& [channel, subscription] : it->second.subscription_by_channel) {
    --channel_states_.at(channel).subscribers;
  }
  totals_.replaced += it->second.queue.replaced();
  totals_.dropped += it->second.queue.dropped();
  totals_.sent_frames += it->second.sent_frames;
  clients_.erase(it);
}

void Hub::subscribe(std::uint64_t client, std::uint32_t subscription_id, std::uint32_t channel_id) {
  std::lock_guard<std::mutex> lock(mutex_);
  Client& c = client_ref(client);
  ChannelState& ch = channel_state(channel_id);
  if (c.channel_by_subscription.count(subscription_id) != 0) {
    throw HubError("subscription id " + std::to_string(subscription_id) + " is already in use");
  }
  if (c.subscription_by_channel.count(channel_id) != 0) {
    throw HubError("already subscribed to channel " + std::to_string(channel_id) + " ('" +
                   ch.spec->channel.topic + "') with subscription id " +
                   std::to_string(c.subscription_by_channel.at(channel_id)));
  }
  c.channel_by_subscription[subscription_id] = channel_id;
  c.subscription_by_channel[channel_id] = subscription_id;
  ++ch.subscribers;
  if (ch.latched.payload) {
    OutgoingFrame f = ch.latched;
    f.subscription_id = subscription_id;
    c.queue.push(std::move(f), ch.spec->coalesce);
  }
}

void Hub::unsubscribe(std::uint64_t client, std::uint32_t subscription_id) {
  std::lock_guard<std::mutex> lock(mutex_);
  Client& c = client_ref(client);
  const auto it = c.channel_by_subscription.find(subscription_id);
  if (it == c.channel_by_subscription.end()) {
    throw HubError("no subscription with id " + std::to_string(subscription_id));
  }
  const std::uint32_t channel_id = it->second;
  c.channel_by_subscription.erase(it);
  c.subscription_by_channel.erase(channel_id);
  c.queue.discard_channel(channel_id);
  --channel_state(channel_id).subscribers;
}

bool Hub::wanted(std::uint32_t channel_id) const {
  std::lock_guard<std::mutex> lock(mutex_);
  const auto it = channel_states_.find(channel_id);
  return it != channel_states_.end() && (it->second.subscribers > 0 || it->second.spec->latched);
}

void Hub::publish(std::uint32_t channel_id, std::uint64_t timestamp_ns, std::string payload) {
  auto shared = std::make_shared<const std::string>(std::move(payload));
  std::lock_guard<std::mutex> lock(mutex_);
  const auto it = channel_states_.find(channel_id);
  if (it == channel_states_.end()) {
    throw std::invalid_argument("publish on unknown channel " + std::to_string(channel_id));
  }
  ChannelState& ch = it->second;
  ++totals_.published;
  OutgoingFrame frame{channel_id, 0, timestamp_ns, shared};
  if (ch.spec->latched) ch.latched = frame;
  if (ch.subscribers == 0) return;
  for (auto& [id, c] : clients_) {
    const auto sub = c.subscription_by_channel.find(channel_id);
    if (sub == c.subscription_by_channel.end()) continue;
    frame.subscription_id = sub->second;
    c.queue.push(frame, ch.spec->coalesce);
  }
}

std::size_t Hub::take_round(std::uint64_t client, std::vector<OutgoingFrame>& out) {
  std::lock_guard<std::mutex> lock(mutex_);
  const auto it = clients_.find(client);
  if (it == clients_.end()) return 0;
  const std::size_t n = it->second.queue.take_all(out);
  if (n > 0) ++it->second.rounds;
  return n;
}

void Hub::record_sent(std::uint64_t client, std::size_t frames, std::size_t bytes) {
  std::lock_guard<std::mutex> lock(mutex_);
  const auto it = clients_.find(client);
  if (it == clients_.end()) return;
  it->second.sent_frames += frames;
  it->second.sent_bytes += bytes;
}

std::vector<ClientStats> Hub::stats() const {
  std::lock_guard<std::mutex> lock(mutex_);
  std::vector<ClientStats> out;
  for (const auto& [id, c] : clients_) {
    ClientStats s;
    s.id = id;
    s.remote = c.remote;
    s.subscriptions = c.channel_by_subscription.size();
    s.queued = c.queue.size();
    s.pushed = c.queue.pushed();
    s.replaced = c.queue.replaced();
    s.dropped = c.queue.dropped();
    s.rounds = c.rounds;
    s.sent_frames = c.sent_frames;
    s.sent_bytes = c.sent_bytes;
    out.push_back(std::move(s));
  }
  return out;
}

HubTotals Hub::totals() const {
  std::lock_guard<std::mutex> lock(mutex_);
  HubTotals t = totals_;
  for (const auto& [id, c] : clients_) {
    t.replaced += c.queue.replaced();
    t.dropped += c.queue.dropped();
    t.sent_frames += c.sent_frames;
  }
  return t;
}

}  // namespace vdr::viz
