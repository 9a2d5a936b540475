#pragma once
// Serialized samples, untouched: a writer and a reader of any of the
// project's types (by its IDL name, e.g. "vdr::msg::HandState") that carry
// the CDR payload exactly as it is on the wire, encapsulation header (4
// octets) included. They match the typed Writer<T> and Reader<T> of the same
// topic (same type name, same key), so a recorder can store what it
// received and a replayer can publish it back without knowing the types.

#include <vdr/dds/dds.hpp>

#include <cstdint>
#include <string>
#include <vector>

namespace vdr::dds {

// One serialized sample (see above).
struct RawSample {
  std::vector<std::uint8_t> cdr;
};

// The fully qualified names of every type of idl/*.idl that is a topic.
const std::vector<std::string>& raw_type_names();

// A writer of serialized samples of `type_name` (one of raw_type_names(),
// else DdsError). `participant` must outlive it.
class RawWriter : public detail::WriterEndpoint {
 public:
  RawWriter(Participant& participant, const std::string& topic, const std::string& type_name,
            QosClass qos);
  // `cdr` must be a complete payload of the type (encapsulation first);
  // false when the middleware refused it (counted in stats()).
  bool write(const std::uint8_t* cdr, std::size_t size);

 private:
  RawSample scratch_;  // reused: write() copies into it
};

// A reader of serialized samples; `callback` runs on the middleware's
// thread for every valid sample. `participant` must outlive it.
class RawReader : public detail::ReaderEndpoint {
 public:
  using Callback = std::function<void(const RawSample& sample, const SampleInfo& info)>;
  RawReader(Participant& participant, const std::string& topic, const std::string& type_name,
            QosClass qos, Callback callback);
};

// The policies of a reader or writer profile of the loaded profile files,
// as words: reliability "reliable" / "best_effort", durability "volatile" /
// "transient_local" / "transient" / "persistent", history "keep_last N" /
// "keep_all". Empty fields when the profile is unknown.
struct ProfileQos {
  std::string reliability;
  std::string durability;
  std::string history;
};
ProfileQos reader_profile_qos(const std::string& profile);
ProfileQos writer_profile_qos(const std::string& profile);

// A payload decoded into, or encoded from, a generated type; for tools and
// tests that look at values. decode() is false for a payload that does not
// decode as T.
template <class T>
bool decode(const std::uint8_t* cdr, std::size_t size, T& sample);
template <class T>
std::vector<std::uint8_t> encode(const T& sample);

#define VDR_DDS_RAW_CODEC(Msg)                                                        \
  template <>                                                                         \
  bool decode<msg::Msg>(const std::uint8_t* cdr, std::size_t size, msg::Msg& sample); \
  template <>                                                                         \
  std::vector<std::uint8_t> encode<msg::Msg>(const msg::Msg& sample);
VDR_DDS_MESSAGE_TYPES(VDR_DDS_RAW_CODEC)
#undef VDR_DDS_RAW_CODEC

}  // namespace vdr::dds
