#pragma once
// One text line per sample, every field in IDL order, doubles in hexadecimal
// (%a: exact), so that a sample decoded by Cyclone DDS (C types from idlc)
// and the same sample decoded by Fast DDS (C++ types from fastddsgen) give
// equal strings exactly when every field is equal. Define
// VDR_INTEROP_CYCLONE_TYPES or VDR_INTEROP_FASTDDS_TYPES before including.

#include <cstdint>
#include <cstdio>
#include <string>

namespace vdr::interop {

class Line {
 public:
  explicit Line(const char* topic) : text_(topic) {}
  Line& field(const char* name, const std::string& value) {
    text_ += ' ';
    text_ += name;
    text_ += '=';
    text_ += value;
    return *this;
  }
  Line& field(const char* name, double value) { return field(name, hex(value)); }
  Line& field(const char* name, std::uint64_t value) { return field(name, std::to_string(value)); }
  Line& field(const char* name, bool value) { return field(name, std::string(value ? "1" : "0")); }
  static std::string hex(double v) {
    char buf[40];
    std::snprintf(buf, sizeof buf, "%a", v);
    return buf;
  }
  const std::string& str() const { return text_; }

 private:
  std::string text_;
};

// Shared by both type sets: accessors differ (struct fields vs. methods), so
// each set provides header/pose/vector helpers with the same output.
inline std::string stages_text(std::uint64_t g, std::uint64_t k, std::uint64_t c, std::uint64_t f,
                               std::uint64_t gr) {
  return std::to_string(g) + "," + std::to_string(k) + "," + std::to_string(c) + "," +
         std::to_string(f) + "," + std::to_string(gr);
}
inline std::string pose_text(double px, double py, double pz, double qx, double qy, double qz,
                             double qw) {
  return Line::hex(px) + "," + Line::hex(py) + "," + Line::hex(pz) + "," + Line::hex(qx) + "," +
         Line::hex(qy) + "," + Line::hex(qz) + "," + Line::hex(qw);
}

#ifdef VDR_INTEROP_CYCLONE_TYPES
#define VDR_HEADER(h)                                                                            \
  field("seq", std::uint64_t{(h).sequence_number})                                               \
      .field("stamp", std::uint64_t{(h).source_stamp_ns})                                        \
      .field("stages",                                                                           \
             stages_text((h).stages.glove_ns, (h).stages.kinematics_ns, (h).stages.collision_ns, \
                         (h).stages.force_ns, (h).stages.grasp_ns))
#define VDR_POSE(p)                                                                  \
  pose_text((p).position_m.x, (p).position_m.y, (p).position_m.z, (p).orientation.x, \
            (p).orientation.y, (p).orientation.z, (p).orientation.w)
#define VDR_COND(c) (std::string((c).satisfied ? "1:" : "0:") + Line::hex((c).margin))

inline std::string format(const vdr_msg_HandState& s) {
  std::string joints, links;
  for (uint32_t i = 0; i < s.joints._length; ++i) {
    const auto& j = s.joints._buffer[i];
    joints += std::string(i ? ";" : "") + j.joint + ":" + Line::hex(j.position_rad) +
              (j.clamped ? ":1" : ":0");
  }
  for (uint32_t i = 0; i < s.links._length; ++i) {
    const auto& l = s.links._buffer[i];
    links += std::string(i ? ";" : "") + l.link + ":" + VDR_POSE(l.T_world_link);
  }
  return Line("HandState")
      .field("source", std::string(s.source_id))
      .VDR_HEADER(s.header)
      .field("joints", joints)
      .field("links", links)
      .field("clamped", std::uint64_t{s.clamped_count})
      .str();
}

inline std::string format(const vdr_msg_GraspStatus& s) {
  return Line("GraspStatus")
      .field("source", std::string(s.source_id))
      .VDR_HEADER(s.header)
      .field("segment", static_cast<std::uint64_t>(s.segment))
      .field("a", VDR_COND(s.coplanar_axis))
      .field("b", VDR_COND(s.force_balance))
      .field("c", VDR_COND(s.friction_cone))
      .field("closure", s.force_closure)
      .field("epsilon", s.epsilon_quality)
      .field("stable", s.stable)
      .field("attached", s.attached)
      .field("object", std::string(s.object))
      .field("parent", std::string(s.parent_frame))
      .field("contacts", std::uint64_t{s.contact_count})
      .str();
}

inline std::string format(const vdr_msg_GraspEvent& s) {
  return Line("GraspEvent")
      .field("source", std::string(s.source_id))
      .VDR_HEADER(s.header)
      .field("event", static_cast<std::uint64_t>(s.event_number))
      .field("kind", static_cast<std::uint64_t>(s.kind))
      .field("from", static_cast<std::uint64_t>(s.from_segment))
      .field("to", static_cast<std::uint64_t>(s.to_segment))
      .field("object", std::string(s.object))
      .field("reason", std::string(s.reason))
      .str();
}

inline std::string format(const vdr_msg_HandCommand& s) {
  std::string joints;
  for (uint32_t i = 0; i < s.joints._length; ++i) {
    const auto& j = s.joints._buffer[i];
    joints += std::string(i ? ";" : "") + j.joint + ":" + Line::hex(j.position_rad);
  }
  return Line("HandCommand")
      .field("source", std::string(s.source_id))
      .VDR_HEADER(s.header)
      .field("wrist", VDR_POSE(s.T_world_wrist))
      .field("joints", joints)
      .field("segment", static_cast<std::uint64_t>(s.segment))
      .field("closure", s.closure)
      .str();
}
#undef VDR_HEADER
#undef VDR_POSE
#undef VDR_COND
#endif  // VDR_INTEROP_CYCLONE_TYPES

#ifdef VDR_INTEROP_FASTDDS_TYPES
#define VDR_HEADER(h)                                                                     \
  field("seq", std::uint64_t{(h).sequence_number()})                                      \
      .field("stamp", std::uint64_t{(h).source_stamp_ns()})                               \
      .field("stages", stages_text((h).stages().glove_ns(), (h).stages().kinematics_ns(), \
                                   (h).stages().collision_ns(), (h).stages().force_ns(),  \
                                   (h).stages().grasp_ns()))
#define VDR_POSE(p)                                                              \
  pose_text((p).position_m().x(), (p).position_m().y(), (p).position_m().z(),    \
            (p).orientation().x(), (p).orientation().y(), (p).orientation().z(), \
            (p).orientation().w())
#define VDR_COND(c) (std::string((c).satisfied() ? "1:" : "0:") + Line::hex((c).margin()))

inline std::string format(const msg::HandState& s) {
  std::string joints, links;
  for (std::size_t i = 0; i < s.joints().size(); ++i) {
    const auto& j = s.joints()[i];
    joints += std::string(i ? ";" : "") + j.joint().to_string() + ":" +
              Line::hex(j.position_rad()) + (j.clamped() ? ":1" : ":0");
  }
  for (std::size_t i = 0; i < s.links().size(); ++i) {
    const auto& l = s.links()[i];
    links += std::string(i ? ";" : "") + l.link().to_string() + ":" + VDR_POSE(l.T_world_link());
  }
  return Line("HandState")
      .field("source", s.source_id().to_string())
      .VDR_HEADER(s.header())
      .field("joints", joints)
      .field("links", links)
      .field("clamped", std::uint64_t{s.clamped_count()})
      .str();
}

inline std::string format(const msg::GraspStatus& s) {
  return Line("GraspStatus")
      .field("source", s.source_id().to_string())
      .VDR_HEADER(s.header())
      .field("segment", static_cast<std::uint64_t>(s.segment()))
      .field("a", VDR_COND(s.coplanar_axis()))
      .field("b", VDR_COND(s.force_balance()))
      .field("c", VDR_COND(s.friction_cone()))
      .field("closure", s.force_closure())
      .field("epsilon", s.epsilon_quality())
      .field("stable", s.stable())
      .field("attached", s.attached())
      .field("object", s.object().to_string())
      .field("parent", s.parent_frame().to_string())
      .field("contacts", std::uint64_t{s.contact_count()})
      .str();
}

inline std::string format(const msg::GraspEvent& s) {
  return Line("GraspEvent")
      .field("source", s.source_id().to_string())
      .VDR_HEADER(s.header())
      .field("event", static_cast<std::uint64_t>(s.event_number()))
      .field("kind", static_cast<std::uint64_t>(s.kind()))
      .field("from", static_cast<std::uint64_t>(s.from_segment()))
      .field("to", static_cast<std::uint64_t>(s.to_segment()))
      .field("object", s.object().to_string())
      .field("reason", s.reason().to_string())
      .str();
}
#undef VDR_HEADER
#undef VDR_POSE
#undef VDR_COND
#endif  // VDR_INTEROP_FASTDDS_TYPES

}  // namespace vdr::interop
