#pragma once
// What vdr-record and vdr-replay share: the system's topics with their types
// and QoS classes, and the omgidl schema of each type.

#include <vdr/dds/dds.hpp>
#include <vdr/service/common.hpp>

#include <CLI/CLI.hpp>

#include <stdexcept>
#include <string>
#include <vector>

namespace vdr::record {

struct TopicInfo {
  std::string topic;      // "vdr/HandState"
  std::string type_name;  // fully qualified IDL name, "vdr::msg::HandState"
  std::string idl_file;   // "hand.idl"
  // The class its writer uses (docs/topics.md); stream topics follow --qos.
  dds::QosClass qos{dds::QosClass::kStream};
  bool stream{true};
};

// The topics of vdr::topics::kAll (vdr/topics/topics.hpp), in its order.
const std::vector<TopicInfo>& system_topics();
// By full name ("vdr/HandState") or short name ("HandState"); null if none.
const TopicInfo* find_topic(const std::string& name);
// A comma-separated list of topic names; empty: every topic. Throws
// std::invalid_argument naming an unknown topic and listing the known ones.
std::vector<TopicInfo> select_topics(const std::string& list);
// The class a reader or writer of `t` uses: `stream_class` (stream or
// lockstep) for the stream topics, the topic's own class otherwise.
dds::QosClass qos_class_for(const TopicInfo& t, dds::QosClass stream_class);

// The IDL text of `idl_file` (one of idl/*.idl) with its #include lines
// replaced by the included files' text, each file once: one self-contained
// text, as Foxglove's omgidl schemas must be. Throws std::invalid_argument
// for an unknown file.
std::string schema_text(const std::string& idl_file);

// The services' --domain, --qos-file and --qos (service::add_dds_options)
// without --source-id: neither tool writes samples of its own. `qos_help`
// says what --qos selects in the tool.
void add_dds_options(CLI::App& app, service::DdsOptions& options, const std::string& qos_help);

// "1.2 MB", "340 kB", "12 B".
std::string human_bytes(double bytes);

}  // namespace vdr::record
