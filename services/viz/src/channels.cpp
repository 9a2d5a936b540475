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

// The foxglove.* schemas are those of the @foxglove/schemas package
// (jsonschema), property for property: the same titles, types, required
// lists, enums and bounds; tests/integration/viz compares them. Only the
// descriptions are ours.
json time_schema(const char* description) {
  json nsec = {{"type", "integer"}, {"minimum", 0}, {"maximum", 999999999}};
  return described(
      {{"type", "object"}, {"title", "time"}, {"properties", {{"sec", integer()}, {"nsec", nsec}}}},
      description);
}
json duration_schema(const char* description) {
  json nsec = {{"type", "integer"}, {"minimum", 0}, {"maximum", 999999999}};
  return described({{"type", "object"},
                    {"title", "duration"},
                    {"properties", {{"sec", {{"type", "integer"}}}, {"nsec", nsec}}}},
                   description);
}
json xyz(const char* title, const char* description) {
  return object(title, {{"x", number()}, {"y", number()}, {"z", number()}}, description);
}
json vector3(const char* description) { return xyz("foxglove.Vector3", description); }
json quaternion(const char* description) {
  return object("foxglove.Quaternion",
                {{"x", number()}, {"y", number()}, {"z", number()}, {"w", number()}}, description);
}
json pose(const char* description) {
  return object("foxglove.Pose",
                {{"position", vector3("m")}, {"orientation", quaternion("unit quaternion")}},
                description);
}
json color(const char* description = "r, g, b, a in 0..1") {
  return object("foxglove.Color",
                {{"r", number()}, {"g", number()}, {"b", number()}, {"a", number()}}, description);
}
// An integer enum as @foxglove/schemas writes it: {"title", "oneOf": [{"title", "const"}]}.
json enumeration(const char* title, std::initializer_list<const char*> names,
                 const char* description = nullptr) {
  json one_of = json::array();
  int value = 0;
  for (const char* name : names) one_of.push_back({{"title", name}, {"const", value++}});
  return described({{"title", title}, {"oneOf", one_of}}, description);
}
json indices() { return array_of(integer()); }
json condition(const char* description) {
  return object(nullptr, {{"satisfied", boolean()}, {"margin", number(">= 0 when satisfied")}},
                description);
}

std::string frame_transforms_schema(const char* stamp, const char* parent, const char* child) {
  const json transform =
      object("foxglove.FrameTransform", {{"timestamp", time_schema(stamp)},
                                         {"parent_frame_id", string(parent)},
                                         {"child_frame_id", string(child)},
                                         {"translation", vector3("T_parent_child, m")},
                                         {"rotation", quaternion("T_parent_child")}});
  return object("foxglove.FrameTransforms", {{"transforms", array_of(transform)}}).dump();
}

std::string scene_update_schema() {
  const json deletion =
      object("foxglove.SceneEntityDeletion",
             {{"timestamp", time_schema(nullptr)},
              {"type", enumeration("foxglove.SceneEntityDeletionType", {"MATCHING_ID", "ALL"})},
              {"id", string()}});
  const json arrow = object("foxglove.ArrowPrimitive", {{"pose", pose(nullptr)},
                                                        {"shaft_length", number()},
                                                        {"shaft_diameter", number()},
                                                        {"head_length", number()},
                                                        {"head_diameter", number()},
                                                        {"color", color()}});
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
  const json line =
      object("foxglove.LinePrimitive",
             {{"type", enumeration("foxglove.LineType", {"LINE_STRIP", "LINE_LOOP", "LINE_LIST"})},
              {"pose", pose(nullptr)},
              {"thickness", number()},
              {"scale_invariant", boolean()},
              {"points", array_of(xyz("foxglove.Point3", nullptr))},
              {"color", color()},
              {"colors", array_of(color())},
              {"indices", indices()}});
  const json triangles = object("foxglove.TriangleListPrimitive",
                                {{"pose", pose(nullptr)},
                                 {"points", array_of(xyz("foxglove.Point3", nullptr))},
                                 {"color", color()},
                                 {"colors", array_of(color())},
                                 {"indices", indices()}});
  const json text = object("foxglove.TextPrimitive", {{"pose", pose(nullptr)},
                                                      {"billboard", boolean()},
                                                      {"font_size", number()},
                                                      {"scale_invariant", boolean()},
                                                      {"color", color()},
                                                      {"text", string()}});
  json data = string("base64, empty: use url");
  data["contentEncoding"] = "base64";
  const json model = object("foxglove.ModelPrimitive",
                            {{"pose", pose("in the entity's frame")},
                             {"scale", vector3(nullptr)},
                             {"color", color()},
                             {"override_color", boolean()},
                             {"url", string("/models/<path relative to the models folder>")},
                             {"media_type", string()},
                             {"data", data}});
  const json key_value = object("foxglove.KeyValuePair", {{"key", string()}, {"value", string()}});
  const json entity = object(
      "foxglove.SceneEntity",
      {{"timestamp", time_schema(nullptr)},
       {"frame_id", string("the link, object or support")},
       {"id", string("the link, object or support")},
       {"lifetime", duration_schema("0: forever")},
       {"frame_locked", boolean()},
       {"metadata", array_of(key_value,
                             "kind: hand|object|support (/scene), robot_hand|robot_object "
                             "(/robot/scene); in_contact: true|false (false on /robot/scene)")},
       {"arrows", array_of(arrow, "always empty")},
       {"cubes", array_of(cube)},
       {"spheres", array_of(sphere)},
       {"cylinders", array_of(cylinder)},
       {"lines", array_of(line, "always empty")},
       {"triangles", array_of(triangles, "always empty")},
       {"texts", array_of(text, "always empty")},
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

json grasp_status_schema() {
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
                                    {"contact_count", integer()}});
}

std::string grasp_event_schema() {
  json kind = string();
  kind["enum"] = {"segment_changed", "attached", "detached", "object_resting"};
  return object("vdr.GraspEvent", {{"sequence", integer()},
                                   {"event_number", integer()},
                                   {"kind", kind},
                                   {"from_segment", string()},
                                   {"to_segment", string()},
                                   {"object", string()},
                                   {"reason", string()}})
      .dump();
}

json object_state_schema() {
  return object("vdr.ObjectState", {{"object_id", string()},
                                    {"parent_frame", string("world or the palm link")},
                                    {"attached", boolean()},
                                    {"resting", boolean()},
                                    {"T_world_object", pose(nullptr)},
                                    {"T_parent_object", pose(nullptr)}});
}

// One state of the grasp service: the GraspStatus and the ObjectState of the
// same glove sample, and the object's transform as in /tf.
std::string grasp_state_schema() {
  json status = grasp_status_schema();
  status["type"] = json::array({"object", "null"});
  status["description"] = "null: no GraspStatus yet (the grasp service's initial object state)";
  const json transform = object("foxglove.FrameTransform",
                                {{"timestamp", time_schema("the glove sample's source stamp")},
                                 {"parent_frame_id", string()},
                                 {"child_frame_id", string()},
                                 {"translation", vector3("T_parent_object, m")},
                                 {"rotation", quaternion("T_parent_object")}});
  return object("vdr.GraspState", {{"sequence", integer("of the glove sample of both halves")},
                                   {"status", status},
                                   {"object", object_state_schema()},
                                   {"transform", transform}})
      .dump();
}

json nullable_number(const char* description) {
  return described({{"type", json::array({"number", "null"})}}, description);
}

std::string robot_state_schema() {
  const json joint = object(nullptr, {{"joint", string()},
                                      {"position_rad", number("measured (m: prismatic)")},
                                      {"velocity_rad_s", number("measured (m/s: prismatic)")}});
  const json contact = object(nullptr, {{"link", string("hand link")},
                                        {"body", string("the object or support it touches")},
                                        {"point_world_m", xyz(nullptr, nullptr)},
                                        {"normal_force_n", number(">= 0")}});
  const json measured = object(nullptr, {{"object", string()},
                                         {"T_world_object", pose(nullptr)},
                                         {"linear_velocity_mps", xyz(nullptr, "world frame")},
                                         {"angular_velocity_rad_s", xyz(nullptr, "world frame")}});
  return object("vdr.RobotState",
                {{"telemetry_sequence", integer("1, 2, 3, ... per sample of the robot")},
                 {"command_sequence", integer("of the last command executed; 0: none yet")},
                 {"command_source_stamp_ns", integer("its glove stamp")},
                 {"measured_ns", integer("robot's system clock")},
                 {"sim_time_s", number("physics time since the robot started")},
                 {"holding", boolean("no command within the deadline")},
                 {"joints", array_of(joint)},
                 {"contacts", array_of(contact)},
                 {"objects", array_of(measured)}})
      .dump();
}

json command_ack_schema() {
  json status = string();
  status["enum"] = {"accepted", "executing", "rejected"};
  return object("vdr.CommandAck", {{"command_sequence", integer()},
                                   {"status", status},
                                   {"reason", string("why it was rejected; empty otherwise")},
                                   {"acked_ns", integer("robot's system clock")},
                                   {"accepted_count", integer("since the robot started")},
                                   {"rejected_count", integer()},
                                   {"last_rejected_sequence", integer("0: none")},
                                   {"last_rejected_reason", string()}});
}

std::string predictive_schema() {
  const json divergence = object(
      nullptr, {{"object", string()},
                {"sequence", described({{"type", json::array({"integer", "null"})}, {"minimum", 0}},
                                       "glove sample whose VE pose was compared (same command)")},
                {"position_m", nullable_number("VE vs robot for the same command")},
                {"angle_rad", nullable_number("VE vs robot for the same command")},
                {"now_position_m", number("the newest of each, as shown")},
                {"now_angle_rad", number("the newest of each, as shown")}});
  json ack = command_ack_schema();
  ack["type"] = json::array({"object", "null"});
  ack["description"] = "the last CommandAck; null before the first";
  return object(
             "vdr.PredictiveDisplay",
             {{"round_trip_ms",
               nullable_number("HandCommand N received -> first RobotState executing N received")},
              {"round_trip_ms_p50", nullable_number("median of the last 256")},
              {"round_trips", integer("commands timed")},
              {"ack_round_trip_ms", nullable_number("HandCommand N -> CommandAck N received")},
              {"ack_round_trip_ms_p50", nullable_number("median of the last 256")},
              {"ack_round_trips", integer()},
              {"command_sequence", integer("the last command the robot executed")},
              {"telemetry_sequence", integer()},
              {"holding", boolean()},
              {"ack", ack},
              {"divergence", array_of(divergence)}})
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
      make(kTfChannel, "/tf", "foxglove.FrameTransforms",
           frame_transforms_schema("the glove sample's source stamp",
                                   "world, or the palm link for a held object",
                                   "a hand link, an object or a support")),
      make(kSceneChannel, "/scene", "foxglove.SceneUpdate", scene_update_schema()),
      make(kHandStateChannel, "/vdr/hand_state", "vdr.HandState", hand_state_schema()),
      make(kContactSetChannel, "/vdr/contact_set", "vdr.ContactSet", contact_set_schema()),
      make(kContactForcesChannel, "/vdr/contact_forces", "vdr.ContactForces",
           contact_forces_schema()),
      make(kGraspStatusChannel, "/vdr/grasp_status", "vdr.GraspStatus",
           grasp_status_schema().dump()),
      make(kGraspEventChannel, "/vdr/grasp_event", "vdr.GraspEvent", grasp_event_schema(), true),
      make(kObjectStateChannel, "/vdr/object_state", "vdr.ObjectState",
           object_state_schema().dump()),
      make(kTopicStatsChannel, "/vdr/topic_stats", "vdr.TopicStats", topic_stats_schema()),
      make(kGraspStateChannel, "/vdr/grasp_state", "vdr.GraspState", grasp_state_schema()),
      make(kRobotTfChannel, "/robot/tf", "foxglove.FrameTransforms",
           frame_transforms_schema("when the robot measured it (RobotState measured_ns)", "world",
                                   "robot/<hand link> or robot/<object>")),
      make(kRobotSceneChannel, "/robot/scene", "foxglove.SceneUpdate", scene_update_schema()),
      make(kRobotStateChannel, "/robot/state", "vdr.RobotState", robot_state_schema()),
      make(kCommandAckChannel, "/robot/command_ack", "vdr.CommandAck", command_ack_schema().dump()),
      make(kPredictiveChannel, "/robot/predictive", "vdr.PredictiveDisplay", predictive_schema()),
  };
}

}  // namespace vdr::viz
