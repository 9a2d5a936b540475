#include "link_transport.hpp"

#include <fastdds/rtps/network/SenderResource.h>

#include <unistd.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <random>
#include <string_view>
#include <utility>

namespace rtps = eprosima::fastrtps::rtps;
namespace frtps = eprosima::fastdds::rtps;

namespace vdr::dds {

namespace {

std::uint64_t fnv1a(std::string_view text) {
  std::uint64_t hash = 0xCBF29CE484222325ULL;
  for (const char c : text) {
    hash ^= static_cast<unsigned char>(c);
    hash *= 0x100000001B3ULL;
  }
  return hash;
}

}  // namespace

// ------------------------------------------------------------ transport

namespace detail {

namespace {

constexpr rtps::octet kMagic = 'V';
constexpr std::size_t kRtpsHeaderBytes = 20;  // "RTPS", version, vendor id, GUID prefix
constexpr std::size_t kPrefixOffset = 8;

rtps::octet segment_mark(link::LinkSegment segment) {
  return segment == link::LinkSegment::kGround ? 'G' : 'S';
}

// The part of the prefix shared by the participants of one process (bytes 0..6).
struct ProcessPrefix {
  std::array<rtps::octet, 7> bytes{};
  ProcessPrefix() {
    bytes[0] = rtps::c_VendorId_eProsima[0];
    bytes[1] = rtps::c_VendorId_eProsima[1];
    std::array<char, 256> host{};
    if (::gethostname(host.data(), host.size() - 1) != 0) host[0] = '\0';
    const std::uint64_t host_hash = fnv1a(host.data());
    bytes[2] = static_cast<rtps::octet>(host_hash & 0xFF);
    bytes[3] = static_cast<rtps::octet>((host_hash >> 8) & 0xFF);
    const auto pid = static_cast<std::uint32_t>(::getpid());
    bytes[4] = static_cast<rtps::octet>(pid & 0xFF);
    bytes[5] = static_cast<rtps::octet>((pid >> 8) & 0xFF);
    std::random_device random;
    bytes[6] = static_cast<rtps::octet>(random() & 0xFF);
  }
};

}  // namespace

rtps::GuidPrefix_t make_segment_prefix(link::LinkSegment segment) {
  static const ProcessPrefix process;
  static std::atomic<std::uint16_t> counter{0};
  const std::uint16_t n = counter.fetch_add(1, std::memory_order_relaxed);
  rtps::GuidPrefix_t prefix;
  std::copy(process.bytes.begin(), process.bytes.end(), prefix.value);
  prefix.value[7] = segment_mark(segment);
  prefix.value[8] = static_cast<rtps::octet>(n & 0xFF);
  prefix.value[9] = static_cast<rtps::octet>((n >> 8) & 0xFF);
  prefix.value[10] = kMagic;
  prefix.value[11] = segment_mark(segment);
  return prefix;
}

std::optional<link::LinkSegment> sender_segment(const rtps::octet* datagram, std::uint32_t size) {
  if (size < kRtpsHeaderBytes || std::memcmp(datagram, "RTPS", 4) != 0) return std::nullopt;
  const rtps::octet* prefix = datagram + kPrefixOffset;
  if (prefix[0] != rtps::c_VendorId_eProsima[0] || prefix[1] != rtps::c_VendorId_eProsima[1] ||
      prefix[10] != kMagic || prefix[7] != prefix[11]) {
    return std::nullopt;
  }
  if (prefix[11] == segment_mark(link::LinkSegment::kGround)) return link::LinkSegment::kGround;
  if (prefix[11] == segment_mark(link::LinkSegment::kSpace)) return link::LinkSegment::kSpace;
  return std::nullopt;
}

void apply_link_setup(const link::LinkSetup& setup, const std::string& participant_name,
                      eprosima::fastdds::dds::DomainParticipantQos& qos) {
  if (!setup.segment) return;
  qos.wire_protocol().prefix = make_segment_prefix(*setup.segment);
  if (!setup.link) return;

  // The profile's UDPv4 settings (interfaces, buffer sizes) carry over; any
  // other transport goes, since shared memory would bypass the link.
  std::shared_ptr<frtps::UDPv4TransportDescriptor> low;
  for (const auto& descriptor : qos.transport().user_transports) {
    if (auto udp = std::dynamic_pointer_cast<frtps::UDPv4TransportDescriptor>(descriptor)) {
      low = std::make_shared<frtps::UDPv4TransportDescriptor>(*udp);
      break;
    }
  }
  if (!low) low = std::make_shared<frtps::UDPv4TransportDescriptor>();
  const std::uint64_t stream_seed =
      fnv1a(participant_name) ^ (static_cast<std::uint64_t>(segment_mark(*setup.segment)) << 56);
  qos.transport().user_transports.clear();
  qos.transport().user_transports.push_back(
      std::make_shared<LinkTransportDescriptor>(low, *setup.link, *setup.segment, stream_seed));
  qos.transport().use_builtin_transports = false;
}

LinkTransportDescriptor::LinkTransportDescriptor(
    std::shared_ptr<frtps::UDPv4TransportDescriptor> low, const link::LinkConfig& link_config,
    link::LinkSegment segment, std::uint64_t seed)
    : ChainingTransportDescriptor(std::move(low)),
      link(link_config),
      own_segment(segment),
      stream_seed(seed) {}

frtps::TransportInterface* LinkTransportDescriptor::create_transport() const {
  return new LinkTransport(*this);
}

LinkTransport::LinkTransport(const LinkTransportDescriptor& descriptor)
    : ChainingTransport(descriptor),
      descriptor_(descriptor),
      model_(descriptor.link, descriptor.stream_seed) {
  if (const char* control = std::getenv("VDR_LINK_CONTROL")) control_file_ = control;
}

bool LinkTransport::outage(link::LinkModel::Clock::time_point now) {
  if (control_file_.empty()) return false;
  if (now - control_checked_ < std::chrono::milliseconds(20)) return down_;
  control_checked_ = now;
  // "down" as the file's first word takes the link down; anything else, or
  // no file, leaves it up.
  bool down = false;
  if (FILE* f = std::fopen(control_file_.c_str(), "r")) {
    char word[8] = {};
    down = std::fscanf(f, "%7s", word) == 1 && std::strcmp(word, "down") == 0;
    std::fclose(f);
  }
  if (down != down_) {
    std::string line = std::string("[vdr-dds] space link ") + (down ? "down" : "up again") + " (" +
                       control_file_ + ")";
    if (!down) line += ", " + std::to_string(dropped_in_outage_) + " datagrams dropped";
    std::fprintf(stderr, "%s\n", line.c_str());
    down_ = down;
    if (down) dropped_in_outage_ = 0;
  }
  return down_;
}

LinkTransport::~LinkTransport() { stop_worker(); }

bool LinkTransport::init(const rtps::PropertyPolicy* properties) {
  if (!low_level_transport_->init(properties)) return false;
  std::lock_guard<std::mutex> lock(mutex_);
  if (!worker_.joinable() && !stopping_) worker_ = std::thread([this] { run_worker(); });
  return true;
}

void LinkTransport::shutdown() {
  stop_worker();
  low_level_transport_->shutdown();
}

frtps::TransportDescriptorInterface* LinkTransport::get_configuration() { return &descriptor_; }

bool LinkTransport::send(rtps::SenderResource* low_sender_resource, const rtps::octet* send_buffer,
                         std::uint32_t send_buffer_size,
                         rtps::LocatorsIterator* destination_locators_begin,
                         rtps::LocatorsIterator* destination_locators_end,
                         const std::chrono::steady_clock::time_point& timeout) {
  return low_sender_resource->send(send_buffer, send_buffer_size, destination_locators_begin,
                                   destination_locators_end, timeout);
}

void LinkTransport::receive(frtps::TransportReceiverInterface* next_receiver,
                            const rtps::octet* receive_buffer, std::uint32_t receive_buffer_size,
                            const rtps::Locator_t& local_locator,
                            const rtps::Locator_t& remote_locator) {
  const auto sender = sender_segment(receive_buffer, receive_buffer_size);
  if (!sender || *sender == descriptor_.own_segment) {
    next_receiver->OnDataReceived(receive_buffer, receive_buffer_size, local_locator,
                                  remote_locator);
    return;
  }
  const auto now = link::LinkModel::Clock::now();
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (stopping_) return;
    if (outage(now)) {
      ++dropped_in_outage_;
      return;
    }
    const auto due = model_.admit(now, receive_buffer_size);
    if (!due) return;
    Pending pending;
    pending.due = *due;
    if (!spare_buffers_.empty()) {
      pending.data = std::move(spare_buffers_.back());
      spare_buffers_.pop_back();
    }
    // The socket reuses receive_buffer as soon as this returns.
    pending.data.assign(receive_buffer, receive_buffer + receive_buffer_size);
    pending.next = next_receiver;
    pending.local = local_locator;
    pending.remote = remote_locator;
    queue_.push_back(std::move(pending));
  }
  wake_.notify_one();
}

void LinkTransport::run_worker() {
  std::unique_lock<std::mutex> lock(mutex_);
  while (!stopping_) {
    if (queue_.empty()) {
      wake_.wait(lock);
      continue;
    }
    const auto due = queue_.front().due;
    if (link::LinkModel::Clock::now() < due) {
      wake_.wait_until(lock, due);
      continue;
    }
    Pending pending = std::move(queue_.front());
    queue_.pop_front();
    lock.unlock();
    pending.next->OnDataReceived(pending.data.data(),
                                 static_cast<std::uint32_t>(pending.data.size()), pending.local,
                                 pending.remote);
    lock.lock();
    constexpr std::size_t kMaxSpareBuffers = 64;
    if (spare_buffers_.size() < kMaxSpareBuffers) spare_buffers_.push_back(std::move(pending.data));
  }
}

void LinkTransport::stop_worker() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stopping_ = true;
    queue_.clear();
  }
  wake_.notify_all();
  // Joining waits for the delivery in flight, if any.
  if (worker_.joinable()) worker_.join();
}

}  // namespace detail
}  // namespace vdr::dds
