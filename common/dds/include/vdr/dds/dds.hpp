#pragma once
// The DDS layer: participants from XML profiles, typed writers and readers.
// This folder is the only code of the project that includes Fast DDS; the
// rest sees the generated IDL types (vdr::msg::*) and this header.

#include <array>
#include <atomic>
#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>

#include <vdr/dds/discovery_server.hpp>
#include <vdr/dds/security.hpp>
#include <vdr/dds/shutdown.hpp>
#include <vdr/link/link.hpp>
#include <vdr/topics/topics.hpp>

// Every IDL type that has a topic, for code that must name each one:
// VDR_DDS_MESSAGE_TYPES(X) expands X(HandCommand) ... X(CommandAck).
#define VDR_DDS_MESSAGE_TYPES(X) \
  X(HandCommand)                 \
  X(HandState)                   \
  X(ContactSet)                  \
  X(ContactForces)               \
  X(GraspStatus)                 \
  X(GraspEvent)                  \
  X(ObjectState)                 \
  X(RobotState)                  \
  X(CommandAck)

namespace vdr::msg {
#define VDR_DDS_DECLARE(Msg) class Msg;
VDR_DDS_MESSAGE_TYPES(VDR_DDS_DECLARE)
#undef VDR_DDS_DECLARE
}  // namespace vdr::msg

namespace vdr::dds {

// Anything the middleware refuses: a profile file that does not load, a
// profile that is missing, an entity that cannot be created. what() names
// the file, profile or topic concerned.
class DdsError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// The QoS classes of docs/qos.md, defined without Fast DDS beside the topics
// (vdr/topics/topics.hpp); each maps to the XML profiles named there.
using QosClass = topics::QosClass;
using topics::qos_class_from_string;
using topics::to_string;

struct ParticipantConfig {
  // nullopt: $VDR_DOMAIN, else 0. Valid: 0..232.
  std::optional<int> domain_id;
  // XML profiles to load. Empty: $VDR_QOS_FILE, else the file Fast DDS loaded
  // itself from $FASTRTPS_DEFAULT_PROFILES_FILE, else default_profiles_file().
  std::string profiles_file;
  std::string participant_profile{"vdr.participant"};
  // Participant name seen by discovery tools, e.g. "vdr-glove".
  std::string name{"vdr"};
  // Segment of the space link (docs/space_link.md): "ground" or "space".
  // Empty: $VDR_SEGMENT, else none (the participant stays outside the link).
  std::string segment;
  // The link applied to traffic from the other segment. nullopt: $VDR_LINK
  // (e.g. "moon"), else none. Needs a segment; see link::resolve_link_setup().
  std::optional<link::LinkConfig> link;
  // DDS Security (docs/security.md). nullopt: $VDR_SECURITY_DIR and
  // $VDR_SECURITY_IDENTITY (vdr-launch sets them for a deployment with
  // `security:`), else none; a config with an empty dir: none. A secured
  // participant's files are checked before it is created (check_security_files()).
  std::optional<SecurityConfig> security;
  // Discovery and interface come from the environment only, as the launcher sets them for a host
  // of a multi-host deployment (vdr/dds/discovery_server.hpp): $VDR_DISCOVERY_SERVERS makes the
  // participant a client of those servers, $VDR_DDS_INTERFACE binds it to that address.
};

// deploy/qos/vdr_profiles.xml of the source tree.
std::string default_profiles_file();
// Resolves and validates a domain id as ParticipantConfig documents; throws DdsError.
int resolve_domain_id(std::optional<int> requested);

// The GUID of a writer (its publication handle): which writer a sample came
// from, whatever the sample says of itself.
using WriterGuid = std::array<std::uint8_t, 16>;
// In hex, the 12 bytes of the prefix, a dot, the 4 of the entity id.
std::string to_hex(const WriterGuid& guid);

struct SampleInfo {
  std::int64_t source_stamp_ns{0};     // writer's clock, ns since the Unix epoch
  std::int64_t reception_stamp_ns{0};  // reader's clock
  WriterGuid writer{};                 // the writer of the sample
};

struct WriterStats {
  int matched_readers{0};
  std::uint64_t written{0};
  std::uint64_t write_failures{0};
  std::uint64_t offered_deadline_missed{0};
};

// What a writer changes in its profile's QoS.
struct WriterOptions {
  // Replaces the profile's ownership strength (exclusive topics): a hot
  // standby writes with a lower one than the primary (docs/qos.md).
  std::optional<std::uint32_t> ownership_strength;
};

struct ReaderStats {
  int matched_writers{0};
  // Matched writers whose liveliness holds (the liveliness-changed status):
  // a writer with MANUAL_BY_TOPIC liveliness that neither wrote nor asserted
  // within its lease, or whose process died, is no longer counted.
  int alive_writers{0};
  std::uint64_t received{0};
  std::uint64_t lost{0};  // sample-lost status: gaps the middleware saw
  std::uint64_t requested_deadline_missed{0};
};

class Participant;

namespace detail {
// Type-erased halves of Writer<T> and Reader<T>; defined in dds.cpp, where
// the generated PubSubTypes are known.
struct TypeHandle;
template <class T>
const TypeHandle& type_handle();
#define VDR_DDS_TYPE_HANDLE(Msg) \
  template <>                    \
  const TypeHandle& type_handle<msg::Msg>();
VDR_DDS_MESSAGE_TYPES(VDR_DDS_TYPE_HANDLE)
#undef VDR_DDS_TYPE_HANDLE

class WriterBase {
 public:
  WriterBase(Participant& participant, const TypeHandle& type, const std::string& topic,
             QosClass qos, const WriterOptions& options = {});
  ~WriterBase();
  WriterBase(const WriterBase&) = delete;
  WriterBase& operator=(const WriterBase&) = delete;

  bool write_erased(const void* sample);
  bool assert_liveliness();
  // The lease of MANUAL_BY_TOPIC liveliness (the profile's), within which the
  // writer must write or assert_liveliness(); nullopt for automatic liveliness.
  std::optional<std::chrono::nanoseconds> manual_liveliness_lease() const;
  WriterStats stats() const;
  bool wait_for_readers(int count, std::chrono::milliseconds timeout) const;
  bool wait_for_acknowledgments(std::chrono::milliseconds timeout) const;
  const std::string& topic() const;
  const std::string& profile() const;
  WriterGuid guid() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

class ReaderBase {
 public:
  using ErasedCallback = std::function<void(const void* sample, const SampleInfo& info)>;
  ReaderBase(Participant& participant, const TypeHandle& type, const std::string& topic,
             QosClass qos, ErasedCallback callback);
  ~ReaderBase();
  ReaderBase(const ReaderBase&) = delete;
  ReaderBase& operator=(const ReaderBase&) = delete;

  bool take_erased(void* sample, SampleInfo* info, std::chrono::nanoseconds timeout);
  // Hands every sample from now on to `callback` on the middleware's thread,
  // as a reader made with one does. With `lock`, each take and its callback
  // happen under it, so that another thread taking under it sees the samples
  // in order; the middleware's thread only tries it (it holds the reader's own
  // mutex, which the lock's holder may need): while another thread holds it,
  // the samples stay in the reader and `busy` is called, for that thread to
  // take them (take_erased). For a reader made without a callback: once only.
  // Samples already waiting stay for take_erased().
  void listen(ErasedCallback callback, std::mutex* lock = nullptr, std::function<void()> busy = {});
  ReaderStats stats() const;
  bool wait_for_writers(int count, std::chrono::milliseconds timeout) const;
  const std::string& topic() const;
  const std::string& profile() const;

  struct Impl;
  Impl& impl() { return *impl_; }

 private:
  std::unique_ptr<Impl> impl_;
};
// What every writer offers (Writer<T>, RawWriter), over its untyped half.
class WriterEndpoint {
 public:
  WriterStats stats() const { return base_.stats(); }
  bool wait_for_readers(int count, std::chrono::milliseconds timeout) const {
    return base_.wait_for_readers(count, timeout);
  }
  // Reliable writers: true once every matched reader acknowledged every sample.
  bool wait_for_acknowledgments(std::chrono::milliseconds timeout) const {
    return base_.wait_for_acknowledgments(timeout);
  }
  const std::string& topic() const { return base_.topic(); }
  // The XML profile the writer was made from (see Participant).
  const std::string& profile() const { return base_.profile(); }
  // Asserts the writer's liveliness without a sample (MANUAL_BY_TOPIC
  // profiles: every write asserts it too). False when the middleware refused.
  bool assert_liveliness() { return base_.assert_liveliness(); }
  std::optional<std::chrono::nanoseconds> manual_liveliness_lease() const {
    return base_.manual_liveliness_lease();
  }
  // The writer's GUID, as readers see it in SampleInfo::writer.
  WriterGuid guid() const { return base_.guid(); }

 protected:
  WriterEndpoint(Participant& participant, const TypeHandle& type, const std::string& topic,
                 QosClass qos, const WriterOptions& options = {})
      : base_(participant, type, topic, qos, options) {}
  WriterBase base_;
};

// What every reader offers (Reader<T>, RawReader), over its untyped half.
class ReaderEndpoint {
 public:
  ReaderStats stats() const { return base_.stats(); }
  bool wait_for_writers(int count, std::chrono::milliseconds timeout) const {
    return base_.wait_for_writers(count, timeout);
  }
  const std::string& topic() const { return base_.topic(); }
  // The XML profile the reader was made from (see Participant).
  const std::string& profile() const { return base_.profile(); }
  // The untyped half, for WaitSet.
  ReaderBase& erased() { return base_; }

 protected:
  ReaderEndpoint(Participant& participant, const TypeHandle& type, const std::string& topic,
                 QosClass qos, ReaderBase::ErasedCallback callback)
      : base_(participant, type, topic, qos, std::move(callback)) {}
  ReaderBase base_;
};
}  // namespace detail

// A typed writer. `participant` must outlive it.
template <class T>
class Writer : public detail::WriterEndpoint {
 public:
  Writer(Participant& participant, const std::string& topic, QosClass qos,
         const WriterOptions& options = {})
      : WriterEndpoint(participant, detail::type_handle<T>(), topic, qos, options) {}
  // False when the middleware refused the sample (counted in stats()).
  bool write(const T& sample) { return base_.write_erased(&sample); }
};

// A typed reader, used either by pulling (take) or with a callback that runs
// on the middleware's thread for every valid sample (then take is not used).
// `participant` must outlive it.
template <class T>
class Reader : public detail::ReaderEndpoint {
 public:
  using Callback = std::function<void(const T& sample, const SampleInfo& info)>;

  Reader(Participant& participant, const std::string& topic, QosClass qos)
      : ReaderEndpoint(participant, detail::type_handle<T>(), topic, qos, nullptr) {}
  Reader(Participant& participant, const std::string& topic, QosClass qos, Callback callback)
      : ReaderEndpoint(participant, detail::type_handle<T>(), topic, qos,
                       [cb = std::move(callback)](const void* sample, const SampleInfo& info) {
                         cb(*static_cast<const T*>(sample), info);
                       }) {}

  // Waits up to `timeout` for a sample and takes the oldest one. False on timeout.
  bool take(T& sample, SampleInfo* info, std::chrono::nanoseconds timeout) {
    return base_.take_erased(&sample, info, timeout);
  }
  // A reader made without a callback: every sample from now on goes to
  // `callback` on the middleware's thread (ReaderBase::listen).
  void listen(Callback callback, std::mutex* lock = nullptr, std::function<void()> busy = {}) {
    base_.listen(
        [cb = std::move(callback)](const void* sample, const SampleInfo& info) {
          cb(*static_cast<const T*>(sample), info);
        },
        lock, std::move(busy));
  }
};

// Blocks a thread until one of its readers has data, wake() is called, or
// shutdown is requested: Fast DDS's WaitSet with each reader's
// data-available StatusCondition and one GuardCondition, which wake() and
// the shutdown request trigger, so no one polls a flag. Readers attached
// must have no callback. Used by one thread at a time (wake(): any thread).
class WaitSet {
 public:
  WaitSet();
  ~WaitSet();
  WaitSet(const WaitSet&) = delete;
  WaitSet& operator=(const WaitSet&) = delete;

  // The reader must stay attached no longer than it lives.
  template <class T>
  void attach(Reader<T>& reader) {
    attach_erased(reader.erased());
  }
  template <class T>
  void detach(Reader<T>& reader) {
    detach_erased(reader.erased());
  }
  // Returns within `timeout`: true when a reader has data or the guard was
  // triggered (wake() or shutdown), false on timeout. The guard is reset on
  // return, so every wake() ends one wait.
  bool wait(std::chrono::nanoseconds timeout);
  void wake();

  void attach_erased(detail::ReaderBase& reader);
  void detach_erased(detail::ReaderBase& reader);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// One DDS domain participant, created from an XML profile. Not copyable.
// Every Writer and Reader made on it must be destroyed before it.
class Participant {
 public:
  explicit Participant(const ParticipantConfig& config);
  ~Participant();
  Participant(const Participant&) = delete;
  Participant& operator=(const Participant&) = delete;

  int domain_id() const;
  const std::string& profiles_file() const;
  // The QoS tier of the participant's link ("geo", "iss", "moon", "etsvii";
  // link::qos_tier()), empty without a link. Writers and readers then take the
  // first profile the file has of "<Topic>.<class>.<tier>.<role>",
  // "<class>.<tier>.<role>", "<Topic>.<class>.<role>", "<class>.<role>".
  const std::string& qos_tier() const;
  // The link the participant applies to what it receives from the other
  // segment; nullopt outside the link or when the link changes nothing.
  const std::optional<link::LinkConfig>& link() const;
  // The checked security files of the participant; nullopt when it is not secured.
  const std::optional<SecurityFiles>& security() const;
  // "multicast discovery", or "discovery servers <list>: reached <ids>" / ": none reached", for
  // the message of a matching timeout (a client that reaches no server matches nobody).
  std::string discovery_summary() const;

  struct Impl;
  Impl& impl() { return *impl_; }

 private:
  std::unique_ptr<Impl> impl_;
};

// At exit: waits until every matched reader of each writer has acknowledged
// every sample, all writers against one deadline, the process's exit budget
// (exit_ack_budget() in shutdown.hpp): however many writers and however many
// readers never acknowledge, the total wait stays within the budget. True when
// everything was acknowledged. Best-effort writers return at once.
template <class... Writers>
bool wait_for_acknowledgments_at_exit(const Writers&... writers) {
  bool all = true;
  ((all = writers.wait_for_acknowledgments(exit_ack_budget_left()) && all), ...);
  return all;
}

}  // namespace vdr::dds
