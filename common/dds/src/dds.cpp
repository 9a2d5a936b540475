#include <vdr/dds/dds.hpp>
#include <vdr/dds/profiles_file.hpp>

#include "link_transport.hpp"
#include "network.hpp"
#include "security_properties.hpp"
#include "type_handle.hpp"

#include <fastdds/dds/core/condition/GuardCondition.hpp>
#include <fastdds/dds/core/condition/StatusCondition.hpp>
#include <fastdds/dds/core/condition/WaitSet.hpp>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/domain/DomainParticipantListener.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>

#ifndef VDR_TYPE_INTROSPECTION
#define VDR_TYPE_INTROSPECTION 0
#endif

#include <vdr_idl/contactPubSubTypes.h>
#include <vdr_idl/forcePubSubTypes.h>
#include <vdr_idl/glovePubSubTypes.h>
#include <vdr_idl/graspPubSubTypes.h>
#include <vdr_idl/handPubSubTypes.h>
#include <vdr_idl/robotPubSubTypes.h>
#if VDR_TYPE_INTROSPECTION
#include <vdr_idl/commonTypeObject.h>
#include <vdr_idl/contactTypeObject.h>
#include <vdr_idl/forceTypeObject.h>
#include <vdr_idl/gloveTypeObject.h>
#include <vdr_idl/graspTypeObject.h>
#include <vdr_idl/handTypeObject.h>
#include <vdr_idl/robotTypeObject.h>
#endif

#include <array>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <mutex>
#include <set>
#include <thread>
#include <vector>

namespace fdds = eprosima::fastdds::dds;
using eprosima::fastrtps::types::ReturnCode_t;

namespace vdr::dds {

namespace detail {
#define VDR_DDS_TYPE(Msg)                                                          \
  template <>                                                                      \
  const TypeHandle& type_handle<vdr::msg::Msg>() {                                 \
    static const TypeHandle handle{                                                \
        vdr::msg::Msg##PubSubType().getName(),                                     \
        []() -> fdds::TopicDataType* { return new vdr::msg::Msg##PubSubType(); }}; \
    return handle;                                                                 \
  }
VDR_DDS_MESSAGE_TYPES(VDR_DDS_TYPE)
#undef VDR_DDS_TYPE
}  // namespace detail

namespace {

constexpr bool kTypeIntrospection = VDR_TYPE_INTROSPECTION != 0;

// A communication status of a reader or writer, read with its getter
// (`&DataReader::get_sample_lost_status`, ...).
template <class Status, class Entity, class Getter>
Status status_of(const Entity* entity, Getter getter) {
  Status status;
  (const_cast<Entity*>(entity)->*getter)(status);
  return status;
}

std::int64_t to_ns(const eprosima::fastrtps::rtps::Time_t& t) {
  return static_cast<std::int64_t>(t.seconds()) * 1'000'000'000LL + t.nanosec();
}

eprosima::fastrtps::Duration_t to_duration(std::chrono::nanoseconds d) {
  const auto ns = std::max<std::int64_t>(0, d.count());
  return eprosima::fastrtps::Duration_t(static_cast<std::int32_t>(ns / 1'000'000'000LL),
                                        static_cast<std::uint32_t>(ns % 1'000'000'000LL));
}

// With VDR_TYPE_INTROSPECTION, registers the TypeObjects of every IDL file
// once per process (before any participant: discovering endpoints that carry
// TypeObjects without them can crash Fast DDS), so that tools without
// compiled types (dynamic-type readers) can introspect every topic. Without
// it there is nothing to register: types are announced by name only, which
// is what Cyclone DDS 0.10 and other vendors accept (docs/topics.md).
void register_type_objects() {
#if VDR_TYPE_INTROSPECTION
  static std::once_flag once;
  std::call_once(once, [] {
    registercommonTypes();
    registergloveTypes();
    registerhandTypes();
    registercontactTypes();
    registerforceTypes();
    registergraspTypes();
    registerrobotTypes();
  });
#endif
}

// Fast DDS keeps loaded profiles in a process-wide registry: load each file once.
void load_profiles_once(const std::string& path) {
  static std::mutex mutex;
  static std::set<std::string> loaded;
  std::lock_guard<std::mutex> lock(mutex);
  if (loaded.count(path) != 0) return;
  load_profiles_file(path);
  loaded.insert(path);
}

// Polls `done` every 5 ms until it holds (true) or `timeout` passes (false).
// Matching is a status, not an event here: polling keeps the entities
// listener-free for it.
template <class Predicate>
bool poll_until(Predicate done, std::chrono::milliseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (!done()) {
    if (std::chrono::steady_clock::now() >= deadline) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return true;
}

std::string resolve_profiles_file(const std::string& requested) {
  if (!requested.empty()) return requested;
  if (const char* env = std::getenv("VDR_QOS_FILE"); env != nullptr && *env != '\0') return env;
  if (const char* env = std::getenv("FASTRTPS_DEFAULT_PROFILES_FILE");
      env != nullptr && *env != '\0') {
    return env;
  }
  return default_profiles_file();
}

}  // namespace

std::string default_profiles_file() { return VDR_DEFAULT_PROFILES_FILE; }

int resolve_domain_id(std::optional<int> requested) {
  int id = 0;
  std::string origin = "the default";
  if (requested) {
    id = *requested;
    origin = "--domain";
  } else if (const char* env = std::getenv("VDR_DOMAIN"); env != nullptr && *env != '\0') {
    char* end = nullptr;
    const long value = std::strtol(env, &end, 10);
    if (end == env || *end != '\0') {
      throw DdsError(std::string("VDR_DOMAIN='") + env + "': not an integer");
    }
    id = static_cast<int>(value);
    origin = "VDR_DOMAIN";
  }
  if (id < 0 || id > 232) {
    throw DdsError("domain id " + std::to_string(id) + " from " + origin +
                   ": out of range, must be 0..232");
  }
  return id;
}

// ---------------------------------------------------------------- Participant

// Which of the participant's discovery servers it has discovered (and not lost) so far.
struct ServerWatch : public fdds::DomainParticipantListener {
  std::vector<DiscoveryServerAddress> servers;  // set before the participant exists
  mutable std::mutex mutex;
  std::set<int> reached;  // ids; guarded by mutex

  void on_participant_discovery(
      fdds::DomainParticipant*,
      eprosima::fastrtps::rtps::ParticipantDiscoveryInfo&& info) override {
    using Info = eprosima::fastrtps::rtps::ParticipantDiscoveryInfo;
    for (const auto& server : servers) {
      if (info.info.m_guid.guidPrefix != detail::discovery_server_prefix(server)) continue;
      std::lock_guard<std::mutex> lock(mutex);
      if (info.status == Info::DISCOVERED_PARTICIPANT) reached.insert(server.id);
      if (info.status == Info::REMOVED_PARTICIPANT || info.status == Info::DROPPED_PARTICIPANT)
        reached.erase(server.id);
    }
  }
};

struct Participant::Impl {
  ServerWatch watch;
  fdds::DomainParticipant* participant{nullptr};
  fdds::Publisher* publisher{nullptr};
  fdds::Subscriber* subscriber{nullptr};
  std::string profiles_file;
  int domain_id{0};
  // True iff the participant applies a space link: its writers and readers
  // then never use data-sharing, which would bypass the link.
  bool link_active{false};
  // The QoS tier of the link (qos_tier()); empty without a link.
  std::string qos_tier;
  std::optional<link::LinkConfig> link;   // link()
  std::optional<SecurityFiles> security;  // security(); set iff secured
  std::mutex mutex;                       // guards topics and the type registrations
  std::map<std::string, fdds::Topic*> topics;

  fdds::Topic* topic(const detail::TypeHandle& type, const std::string& name) {
    std::lock_guard<std::mutex> lock(mutex);
    if (auto it = topics.find(name); it != topics.end()) {
      if (it->second->get_type_name() != type.name) {
        throw DdsError("topic '" + name + "' is already used with type " +
                       it->second->get_type_name() + ", not " + type.name);
      }
      return it->second;
    }
    if (participant->find_type(type.name).empty()) {
      fdds::TypeSupport support(type.make());
      // Without TypeObjects there is no TypeInformation to send either; say
      // so explicitly rather than rely on the factory's lookup finding none.
      support->auto_fill_type_information(kTypeIntrospection);
      support->auto_fill_type_object(kTypeIntrospection);
      if (support.register_type(participant) != ReturnCode_t::RETCODE_OK) {
        throw DdsError("cannot register type " + type.name);
      }
    }
    fdds::Topic* t = participant->create_topic(name, type.name, fdds::TOPIC_QOS_DEFAULT);
    if (t == nullptr) throw DdsError("cannot create topic '" + name + "'");
    topics.emplace(name, t);
    return t;
  }

  // The first profile the file has of, with a link of tier <tier>:
  //   <Topic>.<class>.<tier>.<role>, <class>.<tier>.<role>,
  // then, with or without a link:
  //   <Topic>.<class>.<role>, <class>.<role> (which must exist).
  // `chosen` receives the profile's name.
  template <class Qos, class Entity, class Getter>
  Qos qos_for(Entity* entity, Getter getter, const std::string& topic, QosClass qos_class,
              const char* role, std::string& chosen) {
    Qos qos;
    const std::string cls(to_string(qos_class));
    const std::string short_topic = topic.substr(topic.rfind('/') + 1);
    std::vector<std::string> names;
    if (!qos_tier.empty()) {
      names.push_back(short_topic + "." + cls + "." + qos_tier + "." + role);
      names.push_back(cls + "." + qos_tier + "." + role);
    }
    names.push_back(short_topic + "." + cls + "." + role);
    names.push_back(cls + "." + role);
    for (const auto& name : names) {
      if ((entity->*getter)(name, qos) == ReturnCode_t::RETCODE_OK) {
        chosen = name;
        return qos;
      }
    }
    throw DdsError("QoS profile '" + names.back() + "' not found in '" + profiles_file +
                   "' (topic '" + topic + "')");
  }
};

Participant::Participant(const ParticipantConfig& config) : impl_(std::make_unique<Impl>()) {
  try {
    exit_ack_budget();  // a bad $VDR_EXIT_ACK_BUDGET_S stops the program now, not at exit
  } catch (const std::invalid_argument& e) {
    throw DdsError(e.what());
  }
  register_type_objects();
  impl_->domain_id = resolve_domain_id(config.domain_id);
  impl_->profiles_file = resolve_profiles_file(config.profiles_file);
  load_profiles_once(impl_->profiles_file);

  auto* factory = fdds::DomainParticipantFactory::get_instance();
  fdds::DomainParticipantQos qos;
  if (factory->get_participant_qos_from_profile(config.participant_profile, qos) !=
      ReturnCode_t::RETCODE_OK) {
    throw DdsError("participant profile '" + config.participant_profile + "' not found in '" +
                   impl_->profiles_file + "'");
  }
  qos.name(config.name);
  try {
    impl_->watch.servers = discovery_servers_from_environment();
    detail::apply_network_setup(interface_from_environment(), impl_->watch.servers, qos);
  } catch (const DdsError& e) {
    throw DdsError(std::string("participant '") + config.name + "': " + e.what());
  }
  try {
    const link::LinkSetup link = link::resolve_link_setup(config.link, config.segment);
    detail::apply_link_setup(link, config.name, qos);
    impl_->link_active = link.link.has_value();
    if (link.link) impl_->qos_tier = std::string(link::qos_tier(*link.link, "the link").name);
    impl_->link = link.link;
  } catch (const link::LinkError& e) {
    throw DdsError(std::string("participant '") + config.name + "': " + e.what());
  }
  try {
    if (const auto security = resolve_security(config.security)) {
      impl_->security = security_files(*security);
      check_security_files(*impl_->security);
      detail::apply_security(*impl_->security, qos);
    }
    if (impl_->security && impl_->link_active) {
      // Measured: a secured glove and kinematics on the Moon link saw 1 ms, not 1.3 s.
      throw SecurityError(
          "DDS Security and a space link cannot be combined: under security Fast DDS derives "
          "the participant's GUID prefix from its certificate, which removes the segment mark "
          "the link transport reads, so the link would silently not apply (docs/security.md)");
    }
  } catch (const SecurityError& e) {
    throw DdsError(std::string("participant '") + config.name + "': " + e.what());
  }
  // The listener only sees participant discovery (status mask none): it takes no data.
  impl_->participant = factory->create_participant(
      impl_->domain_id, qos, impl_->watch.servers.empty() ? nullptr : &impl_->watch,
      fdds::StatusMask::none());
  if (impl_->participant == nullptr) {
    throw DdsError("cannot create a participant on domain " + std::to_string(impl_->domain_id) +
                   " with profile '" + config.participant_profile + "' of '" +
                   impl_->profiles_file + "'" +
                   (impl_->security ? " (secured with identity " + impl_->security->certificate +
                                          ": its files passed the checks; Fast DDS's messages "
                                          "above give the reason)"
                                    : std::string()));
  }
  impl_->publisher = impl_->participant->create_publisher(fdds::PUBLISHER_QOS_DEFAULT);
  impl_->subscriber = impl_->participant->create_subscriber(fdds::SUBSCRIBER_QOS_DEFAULT);
  if (impl_->publisher == nullptr || impl_->subscriber == nullptr) {
    factory->delete_participant(impl_->participant);
    throw DdsError("cannot create publisher or subscriber on domain " +
                   std::to_string(impl_->domain_id));
  }
}

Participant::~Participant() {
  if (impl_->participant == nullptr) return;
  // The server watch (the only participant listener) lives in impl_ until after the participant
  // is deleted, so it needs no detaching; DomainParticipant::set_listener() waits for every
  // discovery callback in progress, and one at shutdown left a service hanging past its grace.
  impl_->participant->delete_contained_entities();
  fdds::DomainParticipantFactory::get_instance()->delete_participant(impl_->participant);
}

int Participant::domain_id() const { return impl_->domain_id; }
const std::string& Participant::profiles_file() const { return impl_->profiles_file; }
const std::string& Participant::qos_tier() const { return impl_->qos_tier; }

const std::optional<link::LinkConfig>& Participant::link() const { return impl_->link; }
const std::optional<SecurityFiles>& Participant::security() const { return impl_->security; }

std::string Participant::discovery_summary() const {
  const auto& servers = impl_->watch.servers;
  if (servers.empty()) return "multicast discovery";
  std::string reached;
  {
    std::lock_guard<std::mutex> lock(impl_->watch.mutex);
    for (const int id : impl_->watch.reached)
      reached += (reached.empty() ? "" : ", ") + std::to_string(id);
  }
  return detail::describe_servers(servers) +
         (reached.empty() ? std::string(": none reached") : ": reached " + reached);
}

namespace detail {

// ------------------------------------------------------------------- Writer

struct WriterBase::Impl {
  Participant::Impl* owner{nullptr};
  fdds::DataWriter* writer{nullptr};
  std::string topic;
  std::atomic<std::uint64_t> written{0};
  std::atomic<std::uint64_t> failures{0};
  std::string profile;
  std::optional<std::chrono::nanoseconds> manual_lease;
};

WriterBase::WriterBase(Participant& participant, const TypeHandle& type, const std::string& topic,
                       QosClass qos_class, const WriterOptions& options)
    : impl_(std::make_unique<Impl>()) {
  auto& p = participant.impl();
  impl_->owner = &p;
  impl_->topic = topic;
  fdds::Topic* t = p.topic(type, topic);
  auto qos =
      p.qos_for<fdds::DataWriterQos>(p.publisher, &fdds::Publisher::get_datawriter_qos_from_profile,
                                     topic, qos_class, "writer", impl_->profile);
  if (p.link_active) qos.data_sharing().off();
  if (options.ownership_strength) qos.ownership_strength().value = *options.ownership_strength;
  if (qos.liveliness().kind == fdds::MANUAL_BY_TOPIC_LIVELINESS_QOS) {
    const auto& lease = qos.liveliness().lease_duration;
    impl_->manual_lease =
        std::chrono::seconds(lease.seconds) + std::chrono::nanoseconds(lease.nanosec);
  }
  impl_->writer = p.publisher->create_datawriter(t, qos, nullptr, fdds::StatusMask::none());
  if (impl_->writer == nullptr && p.security) {
    throw DdsError("cannot create a writer on topic '" + topic + "': refused by access control (" +
                   p.security->permissions + " does not allow publishing it?)");
  }
  if (impl_->writer == nullptr) {
    throw DdsError("cannot create a writer on topic '" + topic + "' with QoS class " +
                   std::string(to_string(qos_class)) + " (inconsistent QoS in '" + p.profiles_file +
                   "'?)");
  }
}

WriterBase::~WriterBase() {
  if (impl_->writer != nullptr) impl_->owner->publisher->delete_datawriter(impl_->writer);
}

bool WriterBase::write_erased(const void* sample) {
  // Fast DDS takes a non-const pointer but does not modify the sample.
  if (impl_->writer->write(const_cast<void*>(sample))) {
    impl_->written.fetch_add(1, std::memory_order_relaxed);
    return true;
  }
  impl_->failures.fetch_add(1, std::memory_order_relaxed);
  return false;
}

bool WriterBase::assert_liveliness() {
  return impl_->writer->assert_liveliness() == ReturnCode_t::RETCODE_OK;
}

std::optional<std::chrono::nanoseconds> WriterBase::manual_liveliness_lease() const {
  return impl_->manual_lease;
}

WriterStats WriterBase::stats() const {
  const auto* w = impl_->writer;
  WriterStats s;
  s.matched_readers = status_of<fdds::PublicationMatchedStatus>(
                          w, &fdds::DataWriter::get_publication_matched_status)
                          .current_count;
  s.offered_deadline_missed =
      static_cast<std::uint64_t>(status_of<fdds::OfferedDeadlineMissedStatus>(
                                     w, &fdds::DataWriter::get_offered_deadline_missed_status)
                                     .total_count);
  s.written = impl_->written.load();
  s.write_failures = impl_->failures.load();
  return s;
}

bool WriterBase::wait_for_readers(int count, std::chrono::milliseconds timeout) const {
  return poll_until([&] { return stats().matched_readers >= count; }, timeout);
}

bool WriterBase::wait_for_acknowledgments(std::chrono::milliseconds timeout) const {
  return impl_->writer->wait_for_acknowledgments(to_duration(timeout)) == ReturnCode_t::RETCODE_OK;
}

const std::string& WriterBase::topic() const { return impl_->topic; }
const std::string& WriterBase::profile() const { return impl_->profile; }

namespace {
WriterGuid to_writer_guid(const eprosima::fastrtps::rtps::GUID_t& guid) {
  WriterGuid out{};
  static_assert(sizeof(guid.guidPrefix.value) + sizeof(guid.entityId.value) ==
                std::tuple_size_v<WriterGuid>);
  std::copy(std::begin(guid.guidPrefix.value), std::end(guid.guidPrefix.value), out.begin());
  std::copy(std::begin(guid.entityId.value), std::end(guid.entityId.value),
            out.begin() + sizeof(guid.guidPrefix.value));
  return out;
}
}  // namespace

WriterGuid WriterBase::guid() const { return to_writer_guid(impl_->writer->guid()); }

// ------------------------------------------------------------------- Reader

namespace {
SampleInfo to_sample_info(const fdds::SampleInfo& info) {
  return {to_ns(info.source_timestamp), to_ns(info.reception_timestamp),
          to_writer_guid(info.sample_identity.writer_guid())};
}
}  // namespace

struct ReaderBase::Impl : public fdds::DataReaderListener {
  Participant::Impl* owner{nullptr};
  fdds::DataReader* reader{nullptr};
  const TypeHandle* type{nullptr};
  std::string topic;
  ErasedCallback callback;
  std::string profile;
  std::atomic<std::uint64_t> received{0};
  // Scratch sample for the callback path; only the listener thread touches it.
  std::unique_ptr<fdds::TopicDataType> type_support;
  void* scratch{nullptr};

  // ReaderBase::listen()'s lock, held around each take and its callback, and
  // what is called instead when another thread holds it.
  std::mutex* lock{nullptr};
  std::function<void()> busy;

  void on_data_available(fdds::DataReader* r) override {
    fdds::SampleInfo info;
    for (;;) {
      // Per sample, so that the lock's other users get in between samples of a
      // burst. Only tried: this thread holds the reader's own mutex, which the
      // lock's holder may need (a take, a status), so waiting here could
      // deadlock; the holder takes what stays instead (busy()).
      std::unique_lock<std::mutex> held;
      if (lock != nullptr) {
        held = std::unique_lock<std::mutex>(*lock, std::try_to_lock);
        if (!held.owns_lock()) {
          busy();
          return;
        }
      }
      if (r->take_next_sample(scratch, &info) != ReturnCode_t::RETCODE_OK) break;
      if (!info.valid_data) continue;
      received.fetch_add(1, std::memory_order_relaxed);
      try {
        callback(scratch, to_sample_info(info));
      } catch (const std::exception& e) {
        // An exception must not leave the middleware's thread (std::terminate).
        // Callers that need to carry it to their own thread catch it first
        // (services/service's Listener); here the process is asked to stop.
        std::fprintf(stderr, "[vdr-dds] error: a callback on topic '%s' threw: %s; stopping\n",
                     topic.c_str(), e.what());
        request_shutdown();
      }
    }
  }
};

ReaderBase::ReaderBase(Participant& participant, const TypeHandle& type, const std::string& topic,
                       QosClass qos_class, ErasedCallback callback)
    : impl_(std::make_unique<Impl>()) {
  auto& p = participant.impl();
  impl_->owner = &p;
  impl_->type = &type;
  impl_->topic = topic;
  impl_->callback = std::move(callback);
  fdds::Topic* t = p.topic(type, topic);
  auto qos = p.qos_for<fdds::DataReaderQos>(p.subscriber,
                                            &fdds::Subscriber::get_datareader_qos_from_profile,
                                            topic, qos_class, "reader", impl_->profile);
  if (p.link_active) qos.data_sharing().off();
  fdds::DataReaderListener* listener = nullptr;
  fdds::StatusMask mask = fdds::StatusMask::none();
  if (impl_->callback) {
    impl_->type_support.reset(type.make());
    impl_->scratch = impl_->type_support->createData();
    listener = impl_.get();
    mask = fdds::StatusMask::data_available();
  }
  impl_->reader = p.subscriber->create_datareader(t, qos, listener, mask);
  if (impl_->reader == nullptr && p.security) {
    throw DdsError("cannot create a reader on topic '" + topic + "': refused by access control (" +
                   p.security->permissions + " does not allow subscribing to it?)");
  }
  if (impl_->reader == nullptr) {
    throw DdsError("cannot create a reader on topic '" + topic + "' with QoS class " +
                   std::string(to_string(qos_class)) + " (inconsistent QoS in '" + p.profiles_file +
                   "'?)");
  }
}

ReaderBase::~ReaderBase() {
  if (impl_->reader != nullptr) {
    // Detach first so that no callback runs on a half-destroyed reader.
    impl_->reader->set_listener(nullptr);
    impl_->owner->subscriber->delete_datareader(impl_->reader);
  }
  if (impl_->scratch != nullptr) impl_->type_support->deleteData(impl_->scratch);
}

bool ReaderBase::take_erased(void* sample, SampleInfo* info, std::chrono::nanoseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  fdds::SampleInfo fi;
  for (;;) {
    while (impl_->reader->take_next_sample(sample, &fi) == ReturnCode_t::RETCODE_OK) {
      if (!fi.valid_data) continue;
      impl_->received.fetch_add(1, std::memory_order_relaxed);
      if (info != nullptr) {
        *info = to_sample_info(fi);
      }
      return true;
    }
    const auto left = deadline - std::chrono::steady_clock::now();
    if (left <= std::chrono::nanoseconds::zero()) return false;
    impl_->reader->wait_for_unread_message(to_duration(left));
  }
}

void ReaderBase::listen(ErasedCallback callback, std::mutex* lock, std::function<void()> busy) {
  if (impl_->callback) {
    throw DdsError("the reader of topic '" + impl_->topic + "' already has a callback");
  }
  if (lock != nullptr && !busy) {
    throw DdsError("the reader of topic '" + impl_->topic + "': a listen lock needs a busy call");
  }
  impl_->callback = std::move(callback);
  impl_->lock = lock;
  impl_->busy = std::move(busy);
  impl_->type_support.reset(impl_->type->make());
  impl_->scratch = impl_->type_support->createData();
  if (impl_->reader->set_listener(impl_.get(), fdds::StatusMask::data_available()) !=
      ReturnCode_t::RETCODE_OK) {
    throw DdsError("cannot attach a listener to the reader of topic '" + impl_->topic + "'");
  }
}

ReaderStats ReaderBase::stats() const {
  const auto* r = impl_->reader;
  ReaderStats s;
  s.matched_writers = status_of<fdds::SubscriptionMatchedStatus>(
                          r, &fdds::DataReader::get_subscription_matched_status)
                          .current_count;
  s.alive_writers =
      status_of<fdds::LivelinessChangedStatus>(r, &fdds::DataReader::get_liveliness_changed_status)
          .alive_count;
  s.lost = static_cast<std::uint64_t>(
      status_of<fdds::SampleLostStatus>(r, &fdds::DataReader::get_sample_lost_status).total_count);
  s.requested_deadline_missed =
      static_cast<std::uint64_t>(status_of<fdds::RequestedDeadlineMissedStatus>(
                                     r, &fdds::DataReader::get_requested_deadline_missed_status)
                                     .total_count);
  s.received = impl_->received.load();
  return s;
}

bool ReaderBase::wait_for_writers(int count, std::chrono::milliseconds timeout) const {
  return poll_until([&] { return stats().matched_writers >= count; }, timeout);
}

const std::string& ReaderBase::topic() const { return impl_->topic; }
const std::string& ReaderBase::profile() const { return impl_->profile; }

}  // namespace detail

std::string to_hex(const WriterGuid& guid) {
  static const char* const kHex = "0123456789abcdef";
  std::string out;
  for (std::size_t i = 0; i < guid.size(); ++i) {
    if (i == 12) out += '.';
    out += kHex[guid[i] >> 4];
    out += kHex[guid[i] & 0xf];
  }
  return out;
}

struct WaitSet::Impl {
  fdds::WaitSet waitset;
  fdds::GuardCondition guard;
  int waker_id{0};
  fdds::ConditionSeq active;
};

WaitSet::WaitSet() : impl_(std::make_unique<Impl>()) {
  impl_->waitset.attach_condition(impl_->guard);
  impl_->waker_id =
      add_shutdown_waker([impl = impl_.get()] { impl->guard.set_trigger_value(true); });
}

WaitSet::~WaitSet() {
  remove_shutdown_waker(impl_->waker_id);
  impl_->waitset.detach_condition(impl_->guard);
}

void WaitSet::attach_erased(detail::ReaderBase& reader) {
  fdds::StatusCondition& condition = reader.impl().reader->get_statuscondition();
  condition.set_enabled_statuses(fdds::StatusMask::data_available());
  impl_->waitset.attach_condition(condition);
}

void WaitSet::detach_erased(detail::ReaderBase& reader) {
  impl_->waitset.detach_condition(reader.impl().reader->get_statuscondition());
}

bool WaitSet::wait(std::chrono::nanoseconds timeout) {
  if (timeout < std::chrono::nanoseconds::zero()) timeout = std::chrono::nanoseconds::zero();
  const ReturnCode_t rc = impl_->waitset.wait(impl_->active, to_duration(timeout));
  impl_->guard.set_trigger_value(false);
  return rc == ReturnCode_t::RETCODE_OK;
}

void WaitSet::wake() { impl_->guard.set_trigger_value(true); }
}  // namespace vdr::dds
