#include <vdr/dds/raw.hpp>

#include "type_handle.hpp"

#include <fastdds/rtps/common/SerializedPayload.h>
#include <fastrtps/attributes/PublisherAttributes.h>
#include <fastrtps/attributes/SubscriberAttributes.h>
#include <fastrtps/xmlparser/XMLProfileManager.h>

#include <vdr_idl/contactPubSubTypes.h>
#include <vdr_idl/forcePubSubTypes.h>
#include <vdr_idl/glovePubSubTypes.h>
#include <vdr_idl/graspPubSubTypes.h>
#include <vdr_idl/handPubSubTypes.h>
#include <vdr_idl/robotPubSubTypes.h>

#include <algorithm>
#include <cstring>
#include <map>
#include <memory>
#include <mutex>

namespace fdds = eprosima::fastdds::dds;
namespace rtps = eprosima::fastrtps::rtps;

namespace vdr::dds {

namespace {

// A view of bytes as a payload, for the generated deserialize(); it never
// owns them (SerializedPayload_t frees `data` when destroyed).
class PayloadView {
 public:
  PayloadView(const std::uint8_t* cdr, std::size_t size) {
    payload_.data = const_cast<rtps::octet*>(cdr);
    payload_.length = static_cast<std::uint32_t>(size);
    payload_.max_size = static_cast<std::uint32_t>(size);
  }
  ~PayloadView() { payload_.data = nullptr; }
  PayloadView(const PayloadView&) = delete;
  PayloadView& operator=(const PayloadView&) = delete;
  rtps::SerializedPayload_t* get() { return &payload_; }

 private:
  rtps::SerializedPayload_t payload_;
};

// Registered under the generated type's name, with its size bound and key
// kind (a keyed and an unkeyed topic never match), so that it is the same
// type to every other endpoint. The key of a sample is the generated
// type's key of the decoded payload.
class RawPubSubType : public fdds::TopicDataType {
 public:
  explicit RawPubSubType(fdds::TopicDataType* real) : real_(real) {
    setName(real_->getName());
    m_typeSize = real_->m_typeSize;
    m_isGetKeyDefined = real_->m_isGetKeyDefined;
    scratch_ = real_->createData();
  }
  ~RawPubSubType() override { real_->deleteData(scratch_); }

  bool serialize(void* data, rtps::SerializedPayload_t* payload) override {
    const auto& cdr = static_cast<RawSample*>(data)->cdr;
    if (cdr.size() < 4 || cdr.size() > payload->max_size) return false;
    std::memcpy(payload->data, cdr.data(), cdr.size());
    payload->length = static_cast<std::uint32_t>(cdr.size());
    // Octet 1 of the encapsulation: 0 = CDR big endian, 1 = little endian.
    payload->encapsulation = (cdr[1] & 1U) != 0 ? CDR_LE : CDR_BE;
    return true;
  }

  bool deserialize(rtps::SerializedPayload_t* payload, void* data) override {
    auto& cdr = static_cast<RawSample*>(data)->cdr;
    cdr.assign(payload->data, payload->data + payload->length);
    return true;
  }

  std::function<std::uint32_t()> getSerializedSizeProvider(void* data) override {
    return [data] { return static_cast<std::uint32_t>(static_cast<RawSample*>(data)->cdr.size()); };
  }

  void* createData() override { return new RawSample(); }
  void deleteData(void* data) override { delete static_cast<RawSample*>(data); }

  bool getKey(void* data, rtps::InstanceHandle_t* handle, bool force_md5) override {
    if (!m_isGetKeyDefined) return false;
    const auto& cdr = static_cast<RawSample*>(data)->cdr;
    std::lock_guard<std::mutex> lock(mutex_);
    PayloadView view(cdr.data(), cdr.size());
    try {
      if (!real_->deserialize(view.get(), scratch_)) return false;
    } catch (const std::exception&) {
      return false;  // not a payload of this type: no key, and the middleware drops it
    }
    return real_->getKey(scratch_, handle, force_md5);
  }

 private:
  std::unique_ptr<fdds::TopicDataType> real_;
  std::mutex mutex_;        // guards scratch_: the middleware may ask keys from several threads
  void* scratch_{nullptr};  // a sample of the real type, owned
};

template <class PubSub>
fdds::TopicDataType* make_raw() {
  return new RawPubSubType(new PubSub());
}

template <class PubSub>
detail::TypeHandle raw_handle() {
  return {PubSub().getName(), &make_raw<PubSub>};
}

const std::map<std::string, detail::TypeHandle>& raw_types() {
  static const std::map<std::string, detail::TypeHandle> types = [] {
    std::map<std::string, detail::TypeHandle> m;
#define VDR_DDS_RAW_TYPE(Msg)                    \
  {                                              \
    auto h = raw_handle<msg::Msg##PubSubType>(); \
    m.emplace(h.name, h);                        \
  }
    VDR_DDS_MESSAGE_TYPES(VDR_DDS_RAW_TYPE)
#undef VDR_DDS_RAW_TYPE
    return m;
  }();
  return types;
}

const detail::TypeHandle& raw_type(const std::string& name) {
  const auto& types = raw_types();
  const auto it = types.find(name);
  if (it == types.end()) {
    std::string known;
    for (const auto& [n, h] : types) known += (known.empty() ? "" : ", ") + n;
    throw DdsError("unknown type '" + name + "' (known: " + known + ")");
  }
  return it->second;
}

template <class Qos>
ProfileQos describe(const Qos& qos, const eprosima::fastrtps::HistoryQosPolicy& history) {
  ProfileQos out;
  out.reliability =
      qos.m_reliability.kind == fdds::RELIABLE_RELIABILITY_QOS ? "reliable" : "best_effort";
  switch (qos.m_durability.kind) {
    case fdds::VOLATILE_DURABILITY_QOS:
      out.durability = "volatile";
      break;
    case fdds::TRANSIENT_LOCAL_DURABILITY_QOS:
      out.durability = "transient_local";
      break;
    case fdds::TRANSIENT_DURABILITY_QOS:
      out.durability = "transient";
      break;
    case fdds::PERSISTENT_DURABILITY_QOS:
      out.durability = "persistent";
      break;
  }
  out.history = history.kind == fdds::KEEP_ALL_HISTORY_QOS
                    ? std::string("keep_all")
                    : "keep_last " + std::to_string(history.depth);
  return out;
}

template <class T, class PubSub>
bool decode_with(const std::uint8_t* cdr, std::size_t size, T& sample) {
  PubSub type;
  PayloadView view(cdr, size);
  try {
    return type.deserialize(view.get(), &sample);
  } catch (const std::exception&) {
    return false;  // fastcdr throws more than the NotEnoughMemory the generated code catches
  }
}

template <class T, class PubSub>
std::vector<std::uint8_t> encode_with(const T& sample) {
  PubSub type;
  rtps::SerializedPayload_t payload(type.m_typeSize);
  // fastcdr skips alignment gaps without writing them: zero them so that
  // equal samples encode to equal bytes.
  std::memset(payload.data, 0, payload.max_size);
  if (!type.serialize(const_cast<T*>(&sample), &payload)) {
    throw DdsError(std::string("cannot serialize a ") + type.getName());
  }
  return {payload.data, payload.data + payload.length};
}

}  // namespace

const std::vector<std::string>& raw_type_names() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> v;
    for (const auto& [name, h] : raw_types()) v.push_back(name);
    return v;
  }();
  return names;
}

RawWriter::RawWriter(Participant& participant, const std::string& topic,
                     const std::string& type_name, QosClass qos)
    : WriterEndpoint(participant, raw_type(type_name), topic, qos) {}

bool RawWriter::write(const std::uint8_t* cdr, std::size_t size) {
  scratch_.cdr.assign(cdr, cdr + size);
  return base_.write_erased(&scratch_);
}

RawReader::RawReader(Participant& participant, const std::string& topic,
                     const std::string& type_name, QosClass qos, Callback callback)
    : ReaderEndpoint(participant, raw_type(type_name), topic, qos,
                     [cb = std::move(callback)](const void* sample, const SampleInfo& info) {
                       cb(*static_cast<const RawSample*>(sample), info);
                     }) {}

ProfileQos reader_profile_qos(const std::string& profile) {
  eprosima::fastrtps::SubscriberAttributes atts;
  if (eprosima::fastrtps::xmlparser::XMLProfileManager::fillSubscriberAttributes(
          profile, atts, false) != eprosima::fastrtps::xmlparser::XMLP_ret::XML_OK) {
    return {};
  }
  return describe(atts.qos, atts.topic.historyQos);
}

ProfileQos writer_profile_qos(const std::string& profile) {
  eprosima::fastrtps::PublisherAttributes atts;
  if (eprosima::fastrtps::xmlparser::XMLProfileManager::fillPublisherAttributes(
          profile, atts, false) != eprosima::fastrtps::xmlparser::XMLP_ret::XML_OK) {
    return {};
  }
  return describe(atts.qos, atts.topic.historyQos);
}

#define VDR_DDS_RAW_CODEC(Msg)                                                         \
  template <>                                                                          \
  bool decode<msg::Msg>(const std::uint8_t* cdr, std::size_t size, msg::Msg& sample) { \
    return decode_with<msg::Msg, msg::Msg##PubSubType>(cdr, size, sample);             \
  }                                                                                    \
  template <>                                                                          \
  std::vector<std::uint8_t> encode<msg::Msg>(const msg::Msg& sample) {                 \
    return encode_with<msg::Msg, msg::Msg##PubSubType>(sample);                        \
  }
VDR_DDS_MESSAGE_TYPES(VDR_DDS_RAW_CODEC)
#undef VDR_DDS_RAW_CODEC

}  // namespace vdr::dds
