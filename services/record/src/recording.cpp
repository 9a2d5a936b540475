#include <vdr/record/recording.hpp>

#include <vdr/topics/topics.hpp>

#include <cstdio>
#include <map>
#include <set>
#include <sstream>

namespace vdr::record {

namespace detail {
const std::map<std::string, std::string>& idl_texts();  // idl_texts.cpp, generated
}

const std::vector<TopicInfo>& system_topics() {
  static const std::vector<TopicInfo> all = [] {
    std::vector<TopicInfo> out;
    for (const topics::Topic& t : topics::kAll) {
      out.push_back({t.name, t.type_name, t.idl_file, t.qos, t.qos == topics::QosClass::kStream});
    }
    return out;
  }();
  return all;
}

const TopicInfo* find_topic(const std::string& name) {
  for (const auto& t : system_topics()) {
    if (t.topic == name || t.topic.substr(t.topic.rfind('/') + 1) == name) return &t;
  }
  return nullptr;
}

std::vector<TopicInfo> select_topics(const std::string& list) {
  if (list.empty()) return system_topics();
  std::vector<TopicInfo> out;
  std::set<std::string> seen;
  std::stringstream in(list);
  std::string name;
  while (std::getline(in, name, ',')) {
    if (name.empty()) continue;
    const TopicInfo* t = find_topic(name);
    if (t == nullptr) {
      std::string known;
      for (const auto& k : system_topics()) known += (known.empty() ? "" : ", ") + k.topic;
      throw std::invalid_argument("unknown topic '" + name + "' (known: " + known + ")");
    }
    if (seen.insert(t->topic).second) out.push_back(*t);
  }
  if (out.empty()) throw std::invalid_argument("--topics '" + list + "' names no topic");
  return out;
}

dds::QosClass qos_class_for(const TopicInfo& t, dds::QosClass stream_class) {
  return t.stream ? stream_class : t.qos;
}

namespace {
void resolve(const std::string& file, std::set<std::string>& done, std::string& out) {
  const auto& texts = detail::idl_texts();
  const auto it = texts.find(file);
  if (it == texts.end()) throw std::invalid_argument("no IDL file '" + file + "' in idl/");
  if (!done.insert(file).second) return;
  std::stringstream in(it->second);
  std::string line;
  while (std::getline(in, line)) {
    const auto at = line.find("#include \"");
    if (at != std::string::npos && line.find_first_not_of(" \t") == at) {
      const auto start = at + 10;
      resolve(line.substr(start, line.find('"', start) - start), done, out);
      continue;
    }
    out += line;
    out += '\n';
  }
}
}  // namespace

std::string schema_text(const std::string& idl_file) {
  std::set<std::string> done;
  std::string out;
  resolve(idl_file, done, out);
  return out;
}

std::string human_bytes(double bytes) {
  char buffer[32];
  if (bytes >= 1e6) {
    std::snprintf(buffer, sizeof buffer, "%.1f MB", bytes / 1e6);
  } else if (bytes >= 1e3) {
    std::snprintf(buffer, sizeof buffer, "%.1f kB", bytes / 1e3);
  } else {
    std::snprintf(buffer, sizeof buffer, "%.0f B", bytes);
  }
  return buffer;
}

void add_dds_options(CLI::App& app, service::DdsOptions& options, const std::string& qos_help) {
  service::add_domain_options(app, options);
  app.add_option("--qos", options.stream_qos, qos_help)
      ->check(CLI::IsMember({"stream", "lockstep"}))
      ->capture_default_str();
}

}  // namespace vdr::record
