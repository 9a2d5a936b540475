#pragma once
// The space link inside Fast DDS: a ChainingTransport over UDPv4 that holds
// back, drops and paces every RTPS datagram a participant receives from the
// other segment (docs/space_link.md), by the model of vdr_link. Private to
// vdr_dds.

#include <vdr/link/link.hpp>

#include <fastdds/rtps/transport/ChainingTransport.h>
#include <fastdds/rtps/transport/ChainingTransportDescriptor.h>
#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>
#include <fastdds/rtps/common/GuidPrefix_t.hpp>

#include <condition_variable>
#include <cstdint>
#include <deque>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

namespace vdr::dds::detail {

// The GUID prefix of a participant of `segment`, unique in the process and,
// with overwhelming probability, on the host:
//   [0..1] eProsima vendor id  [2..3] host id (hash of the host name)
//   [4..5] pid (low 16 bits)   [6] random per process   [7] segment mark
//   [8..9] participant counter of the process            [10] 'V'  [11] segment mark
// Segment mark: 'G' ground, 'S' space. Bytes 10..11 identify the sender's
// segment in every RTPS header (a default Fast DDS prefix holds the high bytes
// of a small participant id there, never 'V'); byte 7 makes participants of
// different segments in one process look like different processes to Fast
// DDS, so it never uses intraprocess delivery between them.
eprosima::fastrtps::rtps::GuidPrefix_t make_segment_prefix(link::LinkSegment segment);

// The segment of the participant that sent `datagram` (an RTPS message), read
// from its header's GUID prefix; nullopt when it carries no segment mark or is
// not an RTPS message.
std::optional<link::LinkSegment> sender_segment(const eprosima::fastrtps::rtps::octet* datagram,
                                                std::uint32_t size);

// Applies `setup` to a participant QoS loaded from its profile: the segment's
// GUID prefix, and when a link is set, the link transport chained over the
// profile's first UDPv4 transport (or a default one) as the only transport.
// `participant_name` seeds the link's random streams.
void apply_link_setup(const link::LinkSetup& setup, const std::string& participant_name,
                      eprosima::fastdds::dds::DomainParticipantQos& qos);

struct LinkTransportDescriptor : public eprosima::fastdds::rtps::ChainingTransportDescriptor {
  LinkTransportDescriptor(std::shared_ptr<eprosima::fastdds::rtps::UDPv4TransportDescriptor> low,
                          const link::LinkConfig& link, link::LinkSegment own_segment,
                          std::uint64_t stream_seed);

  eprosima::fastdds::rtps::TransportInterface* create_transport() const override;

  link::LinkConfig link;
  link::LinkSegment own_segment;
  std::uint64_t stream_seed;
};

// Sends pass through untouched. A received datagram from a participant of
// the other segment is copied, run through the LinkModel and delivered from a
// worker thread at its due time (or dropped); everything else is delivered at
// once on the socket's thread, as Fast DDS does without this transport.
class LinkTransport : public eprosima::fastdds::rtps::ChainingTransport {
 public:
  explicit LinkTransport(const LinkTransportDescriptor& descriptor);
  ~LinkTransport() override;
  LinkTransport(const LinkTransport&) = delete;
  LinkTransport& operator=(const LinkTransport&) = delete;

  bool init(const eprosima::fastrtps::rtps::PropertyPolicy* properties) override;
  // Stops delivering: drops what is queued, waits for a delivery in flight,
  // then shuts the UDPv4 transport down. Fast DDS calls it before closing the
  // input channels, so no queued datagram outlives its receiver. Must not be
  // called from a listener callback of this participant.
  void shutdown() override;

  eprosima::fastdds::rtps::TransportDescriptorInterface* get_configuration() override;

  bool send(eprosima::fastrtps::rtps::SenderResource* low_sender_resource,
            const eprosima::fastrtps::rtps::octet* send_buffer, std::uint32_t send_buffer_size,
            eprosima::fastrtps::rtps::LocatorsIterator* destination_locators_begin,
            eprosima::fastrtps::rtps::LocatorsIterator* destination_locators_end,
            const std::chrono::steady_clock::time_point& timeout) override;

  void receive(eprosima::fastdds::rtps::TransportReceiverInterface* next_receiver,
               const eprosima::fastrtps::rtps::octet* receive_buffer,
               std::uint32_t receive_buffer_size,
               const eprosima::fastrtps::rtps::Locator_t& local_locator,
               const eprosima::fastrtps::rtps::Locator_t& remote_locator) override;

 private:
  struct Pending {
    link::LinkModel::Clock::time_point due;
    std::vector<eprosima::fastrtps::rtps::octet> data;
    eprosima::fastdds::rtps::TransportReceiverInterface* next{nullptr};
    eprosima::fastrtps::rtps::Locator_t local;
    eprosima::fastrtps::rtps::Locator_t remote;
  };

  void run_worker();
  void stop_worker();
  // Whether the link is down by its control file ($VDR_LINK_CONTROL): the
  // file is looked at no more than every 20 ms. Called with mutex_ held.
  bool outage(link::LinkModel::Clock::time_point now);

  LinkTransportDescriptor descriptor_;
  std::mutex mutex_;  // guards everything below
  std::condition_variable wake_;
  link::LinkModel model_;
  // Datagrams on the link, due times non-decreasing (LinkModel never reorders).
  std::deque<Pending> queue_;
  // Buffers of delivered datagrams, kept for reuse so that the steady state
  // does not allocate.
  std::vector<std::vector<eprosima::fastrtps::rtps::octet>> spare_buffers_;
  // Set by shutdown(): from then on nothing is queued or delivered.
  bool stopping_{false};
  // The outage control (docs/space_link.md, "Outages"): empty when unset.
  std::string control_file_;
  link::LinkModel::Clock::time_point control_checked_{};
  bool down_{false};
  std::uint64_t dropped_in_outage_{0};
  // Runs run_worker() between init() and shutdown(); joinable iff started.
  std::thread worker_;
};

}  // namespace vdr::dds::detail
