#include <vdr/viz/channels.hpp>

#include <nlohmann/json.hpp>

#include <initializer_list>
#include <string>
#include <utility>

namespace vdr::viz {
namespace {

using nlohmann::json;

json described(json schema, const char* description) {
  if (description != nullptr) schema["description"] = description;
  return schema;
}

json number(const char* description = nullptr) {
  return described({{"type", "number"}}, description);
}
json integer(const char* description = nullptr) {
  return described({{"type", "integer"}, {"minimum", 0}}, description);
}
json boolean(const char* description = nullptr) {
  return described({{"type", "boolean"}}, description);
}
json string(const char* description = nullptr) {
  return described({{"type", "string"}}, description);
}
json array_of(json items, const char* description = nullptr) {
  return described({{"type", "array"}, {"items", std::move(items)}}, description);
}

// An object whose every property is required.
json object(const char* title, std::initializer_list<std::pair<const char*, json>> properties,
            const char* description = nullptr) {
  json props = json::object();
  json required = json::array();
  for (const auto& [name, schema] : properties) {
    props[name] = schema;
    required.push_back(name);
  }
  json out = {{"type", "object"}, {"properties", props}, {"required", required}};
  if (title != nullptr) out["title"] = title;
  return described(std::move(out), description);
}

json time_schema(const char* description) {
  json nsec = {{"type", "integer"}, {"minimum", 0}, {"maximum", 999999999}};
  return object("time", {{"sec", integer()}, {"nsec", nsec}}, description);
}
json vector3(const char* description) {
  return object("foxglove.Vector3", {{"x", number()}, {"y", number()}, {"z", number()}},
                description);
}
json quaternion(const char* description) {
  return object("foxglove.Quaternion",
                {{"x", number()}, {"y", number()}, {"z", number()}, {"w", number()}}, description);
}
json pose(const char* description) {
  return object("foxglove.Pose",
                {{"position", vector3("m")}, {"orientation", quaternion("unit quaternion")}},
                description);
}
json color() {
  return object("foxglove.Color",
                {{"r", number()}, {"g", number()}, {"b", number()}, {"a", number()}}, "0..1");
}
json condition(const char* description) {
  return object(nullptr, {{"satisfied", boolean()}, {"margin", number(">= 0 when satisfied")}},
                description);
}

std::string frame_transforms_schema() {
  const json transform =
      object("foxglove.FrameTransform",
             {{"timestamp", time_schema("the glove sample's source stamp")},
              {"parent_frame_id", string("world, or the palm link for a held object")},
              {"child_frame_id", string("a hand link, an object or a support")},
              {"translation", vector3("T_parent_child, m")},
              {"rotation", quaternion("T_parent_child")}});
  return object("foxglove.FrameTransforms", {{"transforms", array_of(transform)}}).dump();
}

std::string scene_update_schema() {
  const json deletion =
      object("foxglove.SceneEntityDeletion", {{"timestamp", time_schema(nullptr)},
                                              {"type", integer("0: matching id, 1: all")},
                                              {"id", string()}});
  const json cube = object("foxglove.CubePrimitive", {{"pose", pose("in the entity's frame")},
                                                      {"size", vector3("full extent, m")},
                                                      {"color", color()}});
  const json sphere = object("foxglove.SpherePrimitive", {{"pose", pose("in the entity's frame")},
                                                          {"size", vector3("diameters, m")},
                                                          {"color", color()}});
  const json cylinder =
      object("foxglove.CylinderPrimitive", {{"pose", pose("in the entity's frame; axis along z")},
                                            {"size", vector3("diameters (x, y) and length (z), m")},
                                            {"bottom_scale", number()},
                                            {"top_scale", number()},
                                            {"color", color()}});
  const json model = object("foxglove.ModelPrimitive",
                            {{"pose", pose("in the entity's frame")},
                             {"scale", vector3(nullptr)},
                             {"color", color()},
                             {"override_color", boolean()},
                             {"url", string("/models/<path relative to the models folder>")},
                             {"media_type", string()},
                             {"data", string("base64, empty: use url")}});
  const json key_value = object("foxglove.KeyValuePair", {{"key", string()}, {"value", string()}});
  const json unused = array_of({{"type", "object"}}, "always empty");
  const json entity = object(
      "foxglove.SceneEntity",
      {{"timestamp", time_schema(nullptr)},
       {"frame_id", string("the link, object or support")},
       {"id", string("the link, object or support")},
       {"lifetime", object("duration", {{"sec", integer()}, {"nsec", integer()}}, "0: forever")},
       {"frame_locked", boolean()},
       {"metadata", array_of(key_value, "kind: hand|object|support; in_contact: true|false")},
       {"arrows", unused},
       {"cubes", array_of(cube)},
       {"spheres", array_of(sphere)},
       {"cylinders", array_of(cylinder)},
       {"lines", unused},
       {"triangles", unused},
       {"texts", unused},
       {"models", array_of(model)}});
  return object("foxglove.SceneUpdate",
                {{"deletions", array_of(deletion)}, {"entities", array_of(entity)}})
      .dump();
}

std::string hand_state_schema() {
  const json joint = object(nullptr, {{"joint", string()},
                                      {"position_rad", number("after limits and couplings")},
                                      {"clamped", boolean("the command was outside the limits")}});
  return object("vdr.HandState", {{"sequence", integer("of the glove sample")},
                                  {"joints", array_of(joint)},
                                  {"clamped_count", integer()}})
      .dump();
}

std::string contact_set_schema() {
  const json contact = object(
      nullptr,
      {{"link", string()},
       {"object", string()},
       {"depth_m", number("overlap along the normal")},
       {"point_world_m", object(nullptr, {{"x", number()}, {"y", number()}, {"z", number()}})}});
  return object("vdr.ContactSet", {{"sequence", integer()},
                                   {"contacts", array_of(contact)},
                                   {"links_in_contact", array_of(string())}})
      .dump();
}

std::string contact_forces_schema() {
  const json force = object(nullptr, {{"link", string()},
                                      {"object", string()},
                                      {"normal_force_n", number("f, eq. (1)")},
                                      {"total_force_n", number("F = f / cos(theta)")},
                                      {"theta_rad", number("friction angle")},
                                      {"x_m", number("deformation")},
                                      {"xdot_mps", number("eq. (5)")},
                                      {"mu", number()},
                                      {"cone_satisfied", boolean("tan(theta) <= mu, eq. (8)")}});
  return object("vdr.ContactForces", {{"sequence", integer()}, {"forces", array_of(force)}}).dump();
}

std::string grasp_status_schema() {
  json segment = string();
  segment["enum"] = {"idle", "move", "approach", "grasp", "translate", "place", "release"};
  return object("vdr.GraspStatus", {{"sequence", integer()},
                                    {"segment", segment},
                                    {"coplanar_axis", condition("(a)")},
                                    {"force_balance", condition("(b), N")},
                                    {"friction_cone", condition("(c), mu - tan(theta)")},
                                    {"force_closure", boolean()},
                                    {"epsilon_quality", number()},
                                    {"stable", boolean()},
                                    {"attached", boolean()},
                                    {"object", string()},
                                    {"parent_frame", string()},
                                    {"contact_count", integer()}})
      .dump();
}

std::string grasp_event_schema() {
  json kind = string();
  kind["enum"] = {"segment_changed", "attached", "detached", "object_resting"};
  return object("vdr.GraspEvent", {{"sequence", integer()},
                                   {"kind", kind},
                                   {"from_segment", string()},
                                   {"to_segment", string()},
                                   {"object", string()},
                                   {"reason", string()}})
      .dump();
}

std::string object_state_schema() {
  return object("vdr.ObjectState", {{"object_id", string()},
                                    {"parent_frame", string("world or the palm link")},
                                    {"attached", boolean()},
                                    {"resting", boolean()},
                                    {"T_world_object", pose(nullptr)},
                                    {"T_parent_object", pose(nullptr)}})
      .dump();
}

std::string topic_stats_schema() {
  const json topic = object(nullptr, {{"topic", string("DDS topic, e.g. vdr/HandState")},
                                      {"received", integer()},
                                      {"rate_hz", number()},
                                      {"latency_ms_p50", number("reception - source stamp")},
                                      {"latency_ms_last", number()}});
  return object("vdr.TopicStats", {{"topics", array_of(topic)}}).dump();
}

HubChannel make(std::uint32_t id, const char* topic, const char* schema_name, std::string schema,
                bool events = false) {
  HubChannel c;
  c.channel.id = id;
  c.channel.topic = topic;
  c.channel.schema_name = schema_name;
  c.channel.schema = std::move(schema);
  c.coalesce = !events;
  c.latched = !events;
  return c;
}

}  // namespace

std::vector<HubChannel> channel_table() {
  return {
      make(kTfChannel, "/tf", "foxglove.FrameTransforms", frame_transforms_schema()),
      make(kSceneChannel, "/scene", "foxglove.SceneUpdate", scene_update_schema()),
      make(kHandStateChannel, "/vdr/hand_state", "vdr.HandState", hand_state_schema()),
      make(kContactSetChannel, "/vdr/contact_set", "vdr.ContactSet", contact_set_schema()),
      make(kContactForcesChannel, "/vdr/contact_forces", "vdr.ContactForces",
           contact_forces_schema()),
      make(kGraspStatusChannel, "/vdr/grasp_status", "vdr.GraspStatus", grasp_status_schema()),
      make(kGraspEventChannel, "/vdr/grasp_event", "vdr.GraspEvent", grasp_event_schema(), true),
      make(kObjectStateChannel, "/vdr/object_state", "vdr.ObjectState", object_state_schema()),
      make(kTopicStatsChannel, "/vdr/topic_stats", "vdr.TopicStats", topic_stats_schema()),
  };
}

}  // namespace vdr::viz
