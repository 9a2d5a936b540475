// URDF -> Model. urdfdom does the parsing; this file turns its result into the
// immutable Model and rejects what urdfdom lets through (inverted limits, zero
// axes, dangling or cyclic mimics, non-positive sizes, missing meshes).

#include <vdr/model/model.hpp>
#include <vdr/model/package_path.hpp>

#include <console_bridge/console.h>
#include <tinyxml.h>
#include <urdf_parser/urdf_parser.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <mutex>
#include <sstream>
#include <string>
#include <string_view>
#include <unordered_map>
#include <utility>
#include <vector>

namespace vdr::model {
namespace {

namespace fs = std::filesystem;

std::string format_number(double value) {
  std::ostringstream out;
  out << value;
  return out.str();
}

// Collects what urdfdom reports through console_bridge while it parses, so the
// reasons for a rejection end up in the ModelError instead of on the console.
class CapturingHandler final : public console_bridge::OutputHandler {
 public:
  struct Entry {
    std::string text;
    console_bridge::LogLevel level;
    std::string file;
    int line;
  };

  void log(const std::string& text, console_bridge::LogLevel level, const char* filename,
           int line) override {
    entries.push_back({text, level, filename != nullptr ? filename : "", line});
  }

  std::vector<Entry> entries;
};

// Installs a CapturingHandler for its lifetime, with the log level lowered to
// warnings so that no error can be filtered out. console_bridge has a single
// process-wide handler and level, so loads are serialised: each captures only
// its own messages.
class ScopedCapture {
 public:
  ScopedCapture() : lock_(mutex()), previous_level_(console_bridge::getLogLevel()) {
    console_bridge::useOutputHandler(&handler_);
    console_bridge::setLogLevel(console_bridge::CONSOLE_BRIDGE_LOG_WARN);
  }
  ~ScopedCapture() {
    console_bridge::setLogLevel(previous_level_);
    console_bridge::restorePreviousOutputHandler();
  }
  ScopedCapture(const ScopedCapture&) = delete;
  ScopedCapture& operator=(const ScopedCapture&) = delete;

  std::vector<CapturingHandler::Entry>& entries() { return handler_.entries; }

 private:
  static std::mutex& mutex() {
    static std::mutex instance;
    return instance;
  }
  std::lock_guard<std::mutex> lock_;
  console_bridge::LogLevel previous_level_;
  CapturingHandler handler_;
};

// Parses with urdfdom. urdfdom reports some failures only through the console
// (it keeps a link whose <inertial>, <visual> or <collision> failed to parse,
// truncated), so any error it logs rejects the file too. On failure throws a
// ModelError carrying urdfdom's messages; on success passes its warnings on to
// the console as urdfdom would.
urdf::ModelInterfaceSharedPtr parse_with_urdfdom(const std::string& xml,
                                                 const std::string& source_name) {
  urdf::ModelInterfaceSharedPtr parsed;
  std::vector<CapturingHandler::Entry> entries;
  {
    ScopedCapture capture;
    try {
      parsed = urdf::parseURDF(xml);
    } catch (const std::exception& e) {
      capture.entries().push_back({e.what(), console_bridge::CONSOLE_BRIDGE_LOG_ERROR, "", 0});
      parsed.reset();
    }
    entries = std::move(capture.entries());
  }
  const bool logged_error = std::any_of(entries.begin(), entries.end(), [](const auto& entry) {
    return entry.level >= console_bridge::CONSOLE_BRIDGE_LOG_ERROR;
  });
  if (!parsed || logged_error) {
    std::string reasons;
    for (const auto& entry : entries) {
      reasons += (reasons.empty() ? "" : "; ") + entry.text;
    }
    throw ModelError(
        source_name + ": invalid URDF: " +
        (reasons.empty() ? std::string("rejected by urdfdom without a reason") : reasons));
  }
  for (const auto& entry : entries) {
    console_bridge::log(entry.file.c_str(), entry.line, entry.level, "%s", entry.text.c_str());
  }
  return parsed;
}

std::string size_limit_message(const std::string& source_name, std::uintmax_t bytes) {
  return source_name + ": " + std::to_string(bytes) + " bytes exceeds the URDF size limit of " +
         std::to_string(kMaxUrdfBytes) + " bytes";
}

// The text must be UTF-8, as TinyXML reads it: its name reader takes a lead
// byte's length from a table and steps over that many bytes without looking,
// so a lead byte cut off at the end of the text made it read past the buffer
// (found by fuzz_urdf). Checked whatever the XML declaration says: every hand
// description we know is ASCII or UTF-8. Refuses overlong forms, surrogates
// and code points above U+10FFFF too, naming the line and byte.
void check_utf8(const std::string& xml, const std::string& source_name) {
  const std::size_t n = xml.size();
  int line = 1;
  std::size_t line_start = 0;
  for (std::size_t i = 0; i < n;) {
    const auto byte = static_cast<unsigned char>(xml[i]);
    if (byte < 0x80) {
      if (byte == '\n') {
        ++line;
        line_start = i + 1;
      }
      ++i;
      continue;
    }
    std::size_t length = 0;
    std::uint32_t code = 0;
    std::uint32_t smallest = 0;
    if (byte >= 0xC2 && byte <= 0xDF) {
      length = 2;
      code = byte & 0x1Fu;
      smallest = 0x80;
    } else if (byte >= 0xE0 && byte <= 0xEF) {
      length = 3;
      code = byte & 0x0Fu;
      smallest = 0x800;
    } else if (byte >= 0xF0 && byte <= 0xF4) {
      length = 4;
      code = byte & 0x07u;
      smallest = 0x10000;
    }
    bool valid = length != 0 && i + length <= n;
    for (std::size_t k = 1; valid && k < length; ++k) {
      const auto next = static_cast<unsigned char>(xml[i + k]);
      valid = (next & 0xC0u) == 0x80u;
      code = (code << 6) | (next & 0x3Fu);
    }
    valid = valid && code >= smallest && code <= 0x10FFFF && (code < 0xD800 || code > 0xDFFF);
    if (!valid) {
      char hex[8];
      std::snprintf(hex, sizeof hex, "0x%02X", static_cast<unsigned>(byte));
      const char* why = length == 0      ? "is not a UTF-8 lead byte"
                        : i + length > n ? "starts a character the text ends inside"
                                         : "starts an invalid UTF-8 sequence";
      throw ModelError(source_name + ":" + std::to_string(line) + ": byte " + hex + " at column " +
                       std::to_string(i - line_start + 1) + " " + why +
                       " (a URDF is read as UTF-8)");
    }
    i += length;
  }
}

// One pass over the text, without recursion, before any XML parser sees it:
// TinyXML (ours and urdfdom's) recurses once per nesting level, so a deep
// enough file overflows the stack, and urdfdom has no bound on links or
// joints. Counts element nesting and the <link> and <joint> elements directly
// under the root as TinyXML reads them (comments, CDATA, declarations,
// quoted attribute values). Markup it cannot follow ends the scan: TinyXML
// stops at the same place with an error of its own, so it never nests
// deeper than what was scanned.
void check_text_limits(const std::string& xml, const std::string& source_name) {
  if (xml.size() > kMaxUrdfBytes) {
    throw ModelError(size_limit_message(source_name, xml.size()));
  }
  check_utf8(xml, source_name);
  const std::size_t npos = std::string::npos;
  const std::size_t n = xml.size();
  std::size_t i = 0;
  int line = 1;
  int depth = 0;
  int links = 0;
  int joints = 0;
  const auto move_to = [&](std::size_t end) {
    line += static_cast<int>(std::count(xml.begin() + static_cast<std::ptrdiff_t>(i),
                                        xml.begin() + static_cast<std::ptrdiff_t>(end), '\n'));
    i = end;
  };
  const auto is_space = [](char c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r'; };
  while (i < n) {
    const std::size_t open = xml.find('<', i);
    if (open == npos) {
      return;
    }
    move_to(open);
    std::size_t end = npos;
    if (xml.compare(i, 4, "<!--") == 0) {
      end = xml.find("-->", i + 4);
      if (end == npos) return;
      move_to(end + 3);
      continue;
    }
    if (xml.compare(i, 9, "<![CDATA[") == 0) {
      end = xml.find("]]>", i + 9);
      if (end == npos) return;
      move_to(end + 3);
      continue;
    }
    if (xml.compare(i, 2, "<?") == 0 || xml.compare(i, 2, "<!") == 0) {
      end = xml.find('>', i + 2);
      if (end == npos) return;
      move_to(end + 1);
      continue;
    }
    const bool closing = xml.compare(i, 2, "</") == 0;
    const std::size_t name_begin = i + (closing ? 2 : 1);
    std::size_t name_end = name_begin;
    while (name_end < n && !is_space(xml[name_end]) && xml[name_end] != '>' &&
           xml[name_end] != '/') {
      ++name_end;
    }
    // The end of the tag: the first '>' outside a quoted attribute value (a
    // quote opens a value only right after '=').
    std::size_t at = name_end;
    char quote = 0;
    bool after_equals = false;
    for (; at < n; ++at) {
      const char c = xml[at];
      if (quote != 0) {
        if (c == quote) quote = 0;
      } else if (c == '>') {
        break;
      } else if (c == '=') {
        after_equals = true;
      } else if ((c == '"' || c == '\'') && after_equals) {
        quote = c;
        after_equals = false;
      } else if (!is_space(c)) {
        after_equals = false;
      }
    }
    if (at >= n) return;
    if (closing) {
      depth = std::max(0, depth - 1);
    } else if (xml[at - 1] != '/') {
      ++depth;
    }
    const int element_depth = closing ? 0 : depth + (xml[at - 1] == '/' ? 1 : 0);
    if (element_depth > kMaxUrdfNestingDepth) {
      throw ModelError(source_name + ": XML nesting depth exceeds " +
                       std::to_string(kMaxUrdfNestingDepth) + " (at line " + std::to_string(line) +
                       ")");
    }
    if (element_depth == 2) {
      const std::string_view name(xml.data() + name_begin, name_end - name_begin);
      if (name == "link" && ++links > kMaxUrdfLinks) {
        throw ModelError(source_name + ": more than " + std::to_string(kMaxUrdfLinks) +
                         " <link> elements (the limit; link " + std::to_string(links) +
                         " at line " + std::to_string(line) + ")");
      }
      if (name == "joint" && ++joints > kMaxUrdfJoints) {
        throw ModelError(source_name + ": more than " + std::to_string(kMaxUrdfJoints) +
                         " <joint> elements (the limit; joint " + std::to_string(joints) +
                         " at line " + std::to_string(line) + ")");
      }
    }
    move_to(at + 1);
  }
}

// Names an element for error messages: "<source>:<line>: joint 'x'". Lines
// come from a TinyXML pass over the same text urdfdom parsed.
class Locator {
 public:
  Locator(std::string source_name, const TiXmlDocument& document)
      : source_name_(std::move(source_name)) {
    const TiXmlElement* robot = document.RootElement();
    if (robot == nullptr) {
      return;
    }
    for (const TiXmlElement* element = robot->FirstChildElement(); element != nullptr;
         element = element->NextSiblingElement()) {
      const char* name = element->Attribute("name");
      if (name == nullptr) {
        continue;
      }
      if (element->ValueStr() == "link") {
        link_rows_.emplace(name, element->Row());
      } else if (element->ValueStr() == "joint") {
        joint_rows_.emplace(name, element->Row());
        joint_order_.emplace(name, static_cast<int>(joint_order_.size()));
      }
    }
  }

  std::string link(const std::string& name) const { return at(link_rows_, "link", name); }
  std::string joint(const std::string& name) const { return at(joint_rows_, "joint", name); }
  // Position of a joint among the joints of the file, to keep children in file order.
  int joint_order(const std::string& name) const {
    const auto it = joint_order_.find(name);
    return it == joint_order_.end() ? std::numeric_limits<int>::max() : it->second;
  }
  const std::string& source_name() const { return source_name_; }

 private:
  std::string at(const std::unordered_map<std::string, int>& rows, const char* kind,
                 const std::string& name) const {
    const auto it = rows.find(name);
    const std::string line = it == rows.end() ? "" : ":" + std::to_string(it->second);
    return source_name_ + line + ": " + kind + " '" + name + "'";
  }

  std::string source_name_;
  std::unordered_map<std::string, int> link_rows_;
  std::unordered_map<std::string, int> joint_rows_;
  std::unordered_map<std::string, int> joint_order_;
};

Eigen::Isometry3d to_isometry(const urdf::Pose& pose, const std::string& where) {
  const Eigen::Vector3d position(pose.position.x, pose.position.y, pose.position.z);
  const Eigen::Quaterniond rotation(pose.rotation.w, pose.rotation.x, pose.rotation.y,
                                    pose.rotation.z);
  if (!position.allFinite() || !rotation.coeffs().allFinite()) {
    throw ModelError(where + ": <origin> is not finite");
  }
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = rotation.normalized().toRotationMatrix();
  T.translation() = position;
  return T;
}

// `unit` is appended to the value in the message, e.g. " m".
void require_positive(double value, const std::string& what, const char* unit,
                      const std::string& where) {
  if (!(value > 0.0) || !std::isfinite(value)) {
    throw ModelError(where + ": " + what + " " + format_number(value) + unit + " must be positive");
  }
}

bool starts_with(const std::string& text, const std::string& prefix) {
  return text.compare(0, prefix.size(), prefix) == 0;
}

// Resolves a mesh URI to an absolute path of an existing file.
std::string resolve_mesh(const std::string& uri, const std::string& base_dir,
                         const std::string& where) {
  if (starts_with(uri, "package://")) {
    return resolve_package_uri(uri, base_dir, package_search_path(), where);
  }
  std::string path_text = uri;
  if (starts_with(uri, "file://")) {
    path_text = uri.substr(std::string("file://").size());
  } else if (uri.find("://") != std::string::npos) {
    throw ModelError(where + ": mesh '" + uri + "': unsupported URI scheme");
  }
  if (path_text.empty()) {
    throw ModelError(where + ": mesh has an empty filename");
  }
  fs::path path(path_text);
  if (path.is_relative()) {
    path = fs::path(base_dir) / path;
  }
  path = fs::absolute(path).lexically_normal();
  std::error_code error;
  if (!fs::is_regular_file(path, error)) {
    throw ModelError(where + ": mesh file '" + path.string() + "' does not exist");
  }
  return path.string();
}

// Each component > 0; "box size" names them "box size x", "box size y", "box size z".
Eigen::Vector3d positive_vector(const urdf::Vector3& v, const std::string& what, const char* unit,
                                const std::string& where) {
  require_positive(v.x, what + " x", unit, where);
  require_positive(v.y, what + " y", unit, where);
  require_positive(v.z, what + " z", unit, where);
  return Eigen::Vector3d(v.x, v.y, v.z);
}

Geometry convert_geometry(const urdf::Geometry* geometry, const std::string& base_dir,
                          const std::string& where) {
  if (geometry == nullptr) {
    throw ModelError(where + ": has no <geometry>");
  }
  Geometry out;
  switch (geometry->type) {
    case urdf::Geometry::SPHERE: {
      const auto& sphere = static_cast<const urdf::Sphere&>(*geometry);
      out.kind = Geometry::Kind::kSphere;
      out.radius_m = sphere.radius;
      require_positive(sphere.radius, "sphere radius", " m", where);
      break;
    }
    case urdf::Geometry::BOX: {
      const auto& box = static_cast<const urdf::Box&>(*geometry);
      out.kind = Geometry::Kind::kBox;
      out.box_size_m = positive_vector(box.dim, "box size", " m", where);
      break;
    }
    case urdf::Geometry::CYLINDER: {
      const auto& cylinder = static_cast<const urdf::Cylinder&>(*geometry);
      out.kind = Geometry::Kind::kCylinder;
      out.radius_m = cylinder.radius;
      out.length_m = cylinder.length;
      require_positive(cylinder.radius, "cylinder radius", " m", where);
      require_positive(cylinder.length, "cylinder length", " m", where);
      break;
    }
    case urdf::Geometry::MESH: {
      const auto& mesh = static_cast<const urdf::Mesh&>(*geometry);
      out.kind = Geometry::Kind::kMesh;
      out.mesh_scale = positive_vector(mesh.scale, "mesh scale", "", where);
      out.mesh_path = resolve_mesh(mesh.filename, base_dir, where);
      break;
    }
    default:
      throw ModelError(where + ": unknown geometry type");
  }
  return out;
}

// urdfdom's joint type is an unnamed enum.
const char* type_name(int urdf_joint_type) {
  switch (urdf_joint_type) {
    case urdf::Joint::FLOATING:
      return "floating";
    case urdf::Joint::PLANAR:
      return "planar";
    default:
      return "unknown";
  }
}

}  // namespace

Model Model::from_urdf_file(const std::string& path) {
  std::error_code error;
  if (!fs::exists(path, error)) {
    throw ModelError(path + ": cannot read URDF: file does not exist");
  }
  if (!fs::is_regular_file(path, error)) {
    throw ModelError(path + ": cannot read URDF: not a regular file");
  }
  // Before reading: a huge file is refused without holding it in memory.
  const std::uintmax_t bytes = fs::file_size(path, error);
  if (!error && bytes > kMaxUrdfBytes) {
    throw ModelError(size_limit_message(path, bytes));
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    throw ModelError(path + ": cannot read URDF: the file cannot be opened");
  }
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) {
    throw ModelError(path + ": cannot read URDF: read error");
  }
  return from_urdf_string(text.str(), path, fs::absolute(path).parent_path().string());
}

Model Model::from_urdf_string(const std::string& xml, const std::string& source_name,
                              const std::string& base_dir) {
  check_text_limits(xml, source_name);
  TiXmlDocument document;
  document.Parse(xml.c_str());
  if (document.Error()) {
    // TinyXML reports row 0 when there is no position, e.g. for an empty document.
    const std::string position =
        document.ErrorRow() > 0
            ? ":" + std::to_string(document.ErrorRow()) + ":" + std::to_string(document.ErrorCol())
            : "";
    throw ModelError(source_name + position + ": malformed XML: " + document.ErrorDesc());
  }
  const Locator locate(source_name, document);
  const urdf::ModelInterfaceSharedPtr parsed = parse_with_urdfdom(xml, source_name);

  Model model;
  model.name_ = parsed->getName();
  model.source_ = source_name;

  // Depth-first, parents before children, children in the order of their
  // joints in the file; link i > 0 hangs from joint i - 1.
  // The walk is iterative; the depth bound is for whoever walks the Model
  // recursively later.
  std::vector<urdf::LinkConstSharedPtr> order;
  std::vector<std::pair<urdf::LinkConstSharedPtr, int>> stack{{parsed->getRoot(), 0}};
  while (!stack.empty()) {
    const auto [link, depth] = stack.back();
    stack.pop_back();
    if (depth > kMaxKinematicDepth) {
      throw ModelError(locate.link(link->name) + ": is " + std::to_string(depth) +
                       " joints from the root link '" + parsed->getRoot()->name +
                       "': the kinematic tree depth limit is " +
                       std::to_string(kMaxKinematicDepth));
    }
    order.push_back(link);
    std::vector<urdf::JointSharedPtr> children = link->child_joints;
    std::sort(children.begin(), children.end(), [&](const auto& a, const auto& b) {
      return locate.joint_order(a->name) > locate.joint_order(b->name);
    });
    for (const auto& joint : children) {
      urdf::LinkConstSharedPtr child = parsed->getLink(joint->child_link_name);
      // urdfdom accepts a link that is the child of several joints (it keeps
      // the last as the parent): that is not a tree.
      if (child->parent_joint != joint) {
        throw ModelError(locate.link(child->name) + ": is the child of two joints, '" +
                         joint->name + "' and '" + child->parent_joint->name + "'");
      }
      stack.emplace_back(child, depth + 1);
    }
  }

  for (std::size_t i = 0; i < order.size(); ++i) {
    model.link_by_name_.emplace(order[i]->name, static_cast<int>(i));
  }

  for (std::size_t i = 0; i < order.size(); ++i) {
    const urdf::Link& source = *order[i];
    const std::string where = locate.link(source.name);
    Link link;
    link.name = source.name;
    link.index = static_cast<int>(i);
    if (i > 0) {
      link.parent_joint = static_cast<int>(i) - 1;
      link.parent_link = model.link_by_name_.at(source.parent_joint->parent_link_name);
      model.links_[static_cast<std::size_t>(link.parent_link)].child_links.push_back(link.index);
    }
    for (std::size_t c = 0; c < source.collision_array.size(); ++c) {
      const urdf::Collision& collision = *source.collision_array[c];
      const std::string element = where + ": <collision> " + std::to_string(c);
      Shape shape;
      shape.T_link_shape = to_isometry(collision.origin, element);
      shape.geometry = convert_geometry(collision.geometry.get(), base_dir, element);
      link.collisions.push_back(shape);
    }
    for (std::size_t v = 0; v < source.visual_array.size(); ++v) {
      const urdf::Visual& visual = *source.visual_array[v];
      const std::string element = where + ": <visual> " + std::to_string(v);
      Shape shape;
      shape.T_link_shape = to_isometry(visual.origin, element);
      shape.geometry = convert_geometry(visual.geometry.get(), base_dir, element);
      if (visual.material) {
        const urdf::Color& color = visual.material->color;
        shape.rgba = Eigen::Vector4d(color.r, color.g, color.b, color.a);
      }
      link.visuals.push_back(shape);
    }
    if (source.inertial) {
      const double mass_kg = source.inertial->mass;
      if (!(mass_kg >= 0.0)) {
        throw ModelError(where + ": <inertial> mass " + format_number(mass_kg) + " kg is negative");
      }
      link.mass_kg = mass_kg;
    }
    model.links_.push_back(std::move(link));
  }

  for (std::size_t i = 1; i < order.size(); ++i) {
    const urdf::Joint& source = *order[i]->parent_joint;
    const std::string where = locate.joint(source.name);
    Joint joint;
    joint.name = source.name;
    joint.index = static_cast<int>(i) - 1;
    joint.parent_link = model.link_by_name_.at(source.parent_link_name);
    joint.child_link = static_cast<int>(i);
    joint.T_parent_joint = to_isometry(source.parent_to_joint_origin_transform, where);

    const bool angular = source.type != urdf::Joint::PRISMATIC;
    const std::string unit = angular ? " rad" : " m";
    switch (source.type) {
      case urdf::Joint::FIXED:
        joint.type = JointType::kFixed;
        break;
      case urdf::Joint::REVOLUTE:
        joint.type = JointType::kRevolute;
        break;
      case urdf::Joint::CONTINUOUS:
        joint.type = JointType::kContinuous;
        break;
      case urdf::Joint::PRISMATIC:
        joint.type = JointType::kPrismatic;
        break;
      default:
        throw ModelError(where + ": type '" + type_name(source.type) +
                         "' is not supported (fixed, revolute, continuous, prismatic)");
    }

    if (joint.type != JointType::kFixed) {
      const Eigen::Vector3d axis(source.axis.x, source.axis.y, source.axis.z);
      const double norm = axis.norm();
      if (!std::isfinite(norm) || norm < 1e-9) {
        throw ModelError(where + ": <axis> (" + format_number(axis.x()) + " " +
                         format_number(axis.y()) + " " + format_number(axis.z()) +
                         ") is zero or not finite");
      }
      joint.axis = axis / norm;
      if (source.limits) {
        joint.velocity = source.limits->velocity;
        if (!(joint.velocity >= 0.0)) {
          throw ModelError(where + ": velocity limit " + format_number(joint.velocity) + unit +
                           "/s is negative");
        }
      }
    }

    if (joint.type == JointType::kContinuous) {
      joint.lower = -std::numeric_limits<double>::infinity();
      joint.upper = std::numeric_limits<double>::infinity();
    } else if (joint.type != JointType::kFixed) {
      // urdfdom has already rejected revolute and prismatic joints without <limit>.
      joint.lower = source.limits->lower;
      joint.upper = source.limits->upper;
      if (joint.lower > joint.upper) {
        throw ModelError(where + ": lower limit " + format_number(joint.lower) + unit +
                         " above upper limit " + format_number(joint.upper) + unit);
      }
    }

    if (source.mimic) {
      if (joint.type == JointType::kFixed) {
        throw ModelError(where + ": a fixed joint cannot have <mimic>");
      }
      Mimic mimic;
      mimic.multiplier = source.mimic->multiplier;
      mimic.offset = source.mimic->offset;
      joint.mimic = mimic;
    }
    model.joint_by_name_.emplace(joint.name, joint.index);
    model.joints_.push_back(std::move(joint));
  }

  // Mimic drivers, once every joint has its index.
  for (Joint& joint : model.joints_) {
    if (!joint.mimic) {
      continue;
    }
    const std::string& driver_name =
        order[static_cast<std::size_t>(joint.child_link)]->parent_joint->mimic->joint_name;
    const int driver = model.joint_index(driver_name);
    if (driver < 0) {
      throw ModelError(locate.joint(joint.name) + ": <mimic> names unknown joint '" + driver_name +
                       "'");
    }
    if (model.joints_[static_cast<std::size_t>(driver)].type == JointType::kFixed) {
      throw ModelError(locate.joint(joint.name) + ": <mimic> follows fixed joint '" + driver_name +
                       "'");
    }
    joint.mimic->joint = driver;
  }

  // Evaluation order of the mimics: each after its driver. A chain that comes
  // back to a joint already on it is a cycle.
  std::vector<char> placed(model.joints_.size(), 0);
  for (const Joint& start : model.joints_) {
    if (!start.mimic || placed[static_cast<std::size_t>(start.index)]) {
      continue;
    }
    std::vector<int> chain;
    int current = start.index;
    while (model.joints_[static_cast<std::size_t>(current)].mimic &&
           !placed[static_cast<std::size_t>(current)]) {
      if (std::find(chain.begin(), chain.end(), current) != chain.end()) {
        std::string cycle;
        for (const int j : chain) {
          cycle += model.joints_[static_cast<std::size_t>(j)].name + " -> ";
        }
        cycle += model.joints_[static_cast<std::size_t>(current)].name;
        throw ModelError(locate.joint(start.name) + ": <mimic> cycle " + cycle);
      }
      chain.push_back(current);
      current = model.joints_[static_cast<std::size_t>(current)].mimic->joint;
    }
    for (auto it = chain.rbegin(); it != chain.rend(); ++it) {
      placed[static_cast<std::size_t>(*it)] = 1;
      model.mimic_order_.push_back(*it);
    }
  }

  for (Joint& joint : model.joints_) {
    if (joint.type != JointType::kFixed && !joint.mimic) {
      joint.q_index = static_cast<int>(model.actuated_.size());
      model.actuated_.push_back(joint.index);
    }
  }
  return model;
}

}  // namespace vdr::model
