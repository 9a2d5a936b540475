// vdr-viz: every topic of the system for people and tools, on one port:
// the web viewer (static files of services/viz/web, three.js, the models'
// meshes) over HTTP, and the Foxglove WebSocket protocol v1 with the hand's
// and the objects' frames (/tf), their geometry (/scene, links in contact in
// red) and the vdr topics as JSON; the robot's telemetry as a ghost of hand
// and object under robot/ (/robot/tf, /robot/scene) with the round trip and
// the divergence from the VE (/robot/predictive). The DDS readers (monitor QoS class;
// ObjectState and GraspEvent: their own classes, see below) only
// convert and hand samples to the hub; a client that reads slowly, or not
// at all, fills only its own bounded queue (docs/viz.md). It listens on
// 127.0.0.1 unless --bind says otherwise, and with a token lets in only
// requests that carry it (docs/viz.md, "Security").

#include <vdr/dds/shutdown.hpp>
#include <vdr/model/model.hpp>
#include <vdr/scene/scene.hpp>
#include <vdr/service/common.hpp>
#include <vdr/service/package_path_option.hpp>
#include <vdr/topics/topics.hpp>
#include <vdr/viz/access.hpp>
#include <vdr/viz/channels.hpp>
#include <vdr/viz/exporter.hpp>
#include <vdr/viz/hub.hpp>
#include <vdr/viz/scene_builder.hpp>
#include <vdr/viz/server.hpp>
#include <vdr/viz/static_files.hpp>

#include <vdr_idl/contact.h>
#include <vdr_idl/force.h>
#include <vdr_idl/glove.h>
#include <vdr_idl/grasp.h>
#include <vdr_idl/hand.h>
#include <vdr_idl/robot.h>

#include <sys/stat.h>

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace {
constexpr const char* kProgram = "vdr-viz";
constexpr auto kTopicStatsPeriod = std::chrono::milliseconds(500);  // /vdr/topic_stats at 2 Hz

std::string client_line(const std::vector<vdr::viz::ClientStats>& clients) {
  std::ostringstream line;
  line << "clients " << clients.size();
  for (const auto& c : clients) {
    line << " | #" << c.id << " " << c.remote << " subscriptions " << c.subscriptions << " queued "
         << c.queued << " sent " << c.sent_frames << " replaced " << c.replaced << " dropped "
         << c.dropped;
  }
  return line.str();
}

// The address to print for people: a wildcard bind is reachable on loopback.
std::string shown_host(const std::string& bind) {
  if (bind == "0.0.0.0" || bind == "::") return "127.0.0.1";
  if (bind.find(':') != std::string::npos) return "[" + bind + "]";
  return bind;
}

bool is_loopback(const std::string& bind) {
  return bind.rfind("127.", 0) == 0 || bind == "::1" || bind == "localhost";
}

// The token: --token, else --token-file, else $VDR_VIZ_TOKEN; empty: none.
// Throws std::invalid_argument naming the source and what is wrong.
std::string find_token(const std::string& option, const std::string& file) {
  std::string token;
  std::string source;
  if (!option.empty()) {
    token = option;
    source = "--token";
  } else if (!file.empty()) {
    std::ifstream in(file);
    if (!in) throw std::invalid_argument("--token-file '" + file + "': cannot be read");
    std::getline(in, token);
    while (!token.empty() && (token.back() == '\r' || token.back() == ' ')) token.pop_back();
    source = "--token-file '" + file + "'";
    struct stat st {};
    if (::stat(file.c_str(), &st) == 0 && (st.st_mode & (S_IRWXG | S_IRWXO)) != 0) {
      vdr::service::log(kProgram,
                        "warning: " + source + " can be read by other users (chmod 600 it)");
    }
  } else if (const char* env = std::getenv("VDR_VIZ_TOKEN"); env != nullptr) {
    token = env;
    source = "$VDR_VIZ_TOKEN";
    if (token.empty()) return token;  // set but empty: as if not set
  } else {
    return token;
  }
  if (const std::string problem = vdr::viz::token_problem(token); !problem.empty()) {
    throw std::invalid_argument(source + ": not a usable token: " + problem);
  }
  return token;
}
}  // namespace

int main(int argc, char** argv) {
  using namespace vdr;
  CLI::App app{
      "Visualization export: the web viewer and the Foxglove WebSocket protocol (frames, scene "
      "geometry, every vdr topic as JSON) on one HTTP + WebSocket port.",
      kProgram};
  int port = 8080;
  std::string bind_address = "127.0.0.1";
  std::string web_root = VDR_VIZ_WEB_ROOT;
  std::string model_path;
  std::string scene_path;
  std::string models_dir = std::string(VDR_SOURCE_DIR) + "/deploy/models";
  double max_rate_hz = 60.0;
  int queue_limit = 64;
  double report_period_s = 0.0;
  std::string token_option;
  std::string token_file;
  int max_connections = 128;
  int max_header_kib = 16;
  double idle_timeout_s = 30.0;
  service::DdsOptions dds_options;
  app.add_option("--port", port, "HTTP and WebSocket port (0: any free one, printed at start)")
      ->check(CLI::Range(0, 65535))
      ->capture_default_str();
  app.add_option("--bind", bind_address,
                 "Address to listen on (0.0.0.0: every interface; then give a token)")
      ->capture_default_str();
  app.add_option("--token", token_option,
                 "Token every request must carry (?token=, cookie, Bearer); visible in ps: "
                 "prefer --token-file or $VDR_VIZ_TOKEN (docs/viz.md, Security)");
  app.add_option("--token-file", token_file,
                 "File whose first line is the token (instead of --token)")
      ->check(CLI::ExistingFile);
  app.add_option("--max-connections", max_connections,
                 "Open HTTP and WebSocket connections at most; more are answered 503")
      ->check(CLI::Range(1, 100000))
      ->capture_default_str();
  app.add_option("--max-header-kib", max_header_kib,
                 "Request line and headers at most, KiB; larger requests are answered 431")
      ->check(CLI::Range(1, 1024))
      ->capture_default_str();
  app.add_option("--idle-timeout", idle_timeout_s,
                 "Seconds an HTTP connection may take to send a whole request, or stay idle")
      ->check(CLI::Range(0.01, 3600.0))
      ->capture_default_str();
  auto* web_root_option = app.add_option("--web-root", web_root,
                                         "Folder of the web page (index.html, node_modules/three)")
                              ->capture_default_str();
  app.add_option("--model", model_path, "Hand URDF (default: the scene's hand)")
      ->check(CLI::ExistingFile);
  app.add_option("--scene", scene_path, "Scene file (YAML): the objects and supports shown")
      ->check(CLI::ExistingFile);
  app.add_option("--models-dir", models_dir,
                 "Folder that relative model paths refer to; served under /models/")
      ->capture_default_str();
  app.add_option("--max-rate-hz", max_rate_hz, "Sending rounds per second and client, at most")
      ->check(CLI::Range(0.1, 1000.0))
      ->capture_default_str();
  app.add_option("--queue-limit", queue_limit,
                 "Frames that may wait per client; beyond it the oldest are dropped")
      ->check(CLI::Range(1, 1000000))
      ->capture_default_str();
  app.add_option("--report-period", report_period_s,
                 "Seconds between lines with every client's counters (0: none)")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  // --qos is accepted like everywhere, but the readers always use the
  // monitor class: they must not change what any writer does.
  service::add_package_path_option(app);
  service::add_dds_options(app, dds_options, "viz");
  if (const int code = service::parse_command_line(app, argc, argv); code >= 0) return code;

  dds::install_shutdown_handlers();
  try {
    namespace fs = std::filesystem;
    scene::Scene world;
    if (!scene_path.empty()) world = scene::load_scene(scene_path, models_dir);
    if (model_path.empty()) model_path = world.hand_model_path;
    if (model_path.empty()) {
      throw std::invalid_argument("no hand model: give --model, or --scene with a 'hand' key");
    }
    const model::Model hand = model::Model::from_urdf_file(model_path);
    if (!fs::is_directory(web_root)) {
      if (web_root_option->count() > 0) {
        throw std::invalid_argument("--web-root '" + web_root + "': not a folder");
      }
      service::log(kProgram, "no web page in '" + web_root +
                                 "': the viewer's routes answer 404 (Foxglove clients work)");
    }
    const viz::SceneBuilder scene_builder(hand, world, models_dir);
    viz::Hub hub(viz::channel_table(), static_cast<std::size_t>(queue_limit));
    viz::Exporter exporter(hub, scene_builder, static_cast<std::int64_t>(service::now_ns()));
    const std::string token = find_token(token_option, token_file);
    // The meshes outside the models folder (package:// meshes from the
    // package path, absolute paths) are served one by one, nothing beside them.
    const viz::StaticFileResolver files(web_root, models_dir, scene_builder.mesh_files());

    dds::Participant participant(dds_options.participant_config(kProgram));
    const auto qos = dds::QosClass::kMonitor;
    using dds::SampleInfo;
    dds::Reader<msg::HandCommand> commands(participant, topics::kHandCommand, qos,
                                           [&](const msg::HandCommand& s, const SampleInfo& i) {
                                             exporter.on_hand_command(s, i.reception_stamp_ns);
                                           });
    dds::Reader<msg::HandState> states(participant, topics::kHandState, qos,
                                       [&](const msg::HandState& s, const SampleInfo& i) {
                                         exporter.on_hand_state(s, i.reception_stamp_ns);
                                       });
    dds::Reader<msg::ContactSet> contacts(participant, topics::kContactSet, qos,
                                          [&](const msg::ContactSet& s, const SampleInfo& i) {
                                            exporter.on_contact_set(s, i.reception_stamp_ns);
                                          });
    dds::Reader<msg::ContactForces> forces(participant, topics::kContactForces, qos,
                                           [&](const msg::ContactForces& s, const SampleInfo& i) {
                                             exporter.on_contact_forces(s, i.reception_stamp_ns);
                                           });
    dds::Reader<msg::GraspStatus> statuses(participant, topics::kGraspStatus, qos,
                                           [&](const msg::GraspStatus& s, const SampleInfo& i) {
                                             exporter.on_grasp_status(s, i.reception_stamp_ns);
                                           });
    // Events are all queued to the clients, so none may be lost on the way
    // in: a best-effort reader drops samples when its socket buffer
    // overflows under load. The event writer keeps every event (docs/qos.md),
    // so a reliable reader never holds it back.
    dds::Reader<msg::GraspEvent> events(participant, topics::kGraspEvent, dds::QosClass::kEvent,
                                        [&](const msg::GraspEvent& s, const SampleInfo& i) {
                                          exporter.on_grasp_event(s, i.reception_stamp_ns);
                                        });
    // ObjectState's ownership is exclusive and ownership kinds must match:
    // tools read it with the state class (docs/qos.md). Keep last 1, so it
    // never holds the grasp service back either.
    dds::Reader<msg::ObjectState> objects(participant, topics::kObjectState, dds::QosClass::kState,
                                          [&](const msg::ObjectState& s, const SampleInfo& i) {
                                            exporter.on_object_state(s, i.reception_stamp_ns);
                                          });

    // The robot across the link: its telemetry becomes the ghost and the
    // predictive display's figures (docs/viz.md). Both are stream topics
    // (docs/qos.md); the monitor class asks nothing of their writer.
    dds::Reader<msg::RobotState> robot_states(participant, topics::kRobotState, qos,
                                              [&](const msg::RobotState& s, const SampleInfo& i) {
                                                exporter.on_robot_state(s, i.reception_stamp_ns);
                                              });
    dds::Reader<msg::CommandAck> acks(participant, topics::kCommandAck, qos,
                                      [&](const msg::CommandAck& s, const SampleInfo& i) {
                                        exporter.on_command_ack(s, i.reception_stamp_ns);
                                      });

    viz::ServerConfig server_config;
    server_config.bind_address = bind_address;
    server_config.port = static_cast<std::uint16_t>(port);
    server_config.max_rate_hz = max_rate_hz;
    server_config.name = kProgram;
    server_config.session_id = std::to_string(service::now_ns());
    server_config.log = [](const std::string& line) { service::log(kProgram, line); };
    server_config.token = token;
    server_config.max_connections = static_cast<std::size_t>(max_connections);
    server_config.max_header_bytes = static_cast<std::size_t>(max_header_kib) * 1024;
    server_config.idle_timeout =
        std::chrono::milliseconds(static_cast<std::int64_t>(std::llround(idle_timeout_s * 1000.0)));
    viz::Server server(server_config, hub, files);
    service::log(kProgram, "domain " + std::to_string(participant.domain_id()) + ", " +
                               std::to_string(hand.links().size()) + " hand links, " +
                               std::to_string(world.objects.size()) + " objects, " +
                               std::to_string(world.supports.size()) + " supports, " +
                               std::to_string(scene_builder.mesh_files().size()) +
                               " meshes outside the models folder, web root " + web_root);
    if (token.empty() && !is_loopback(bind_address)) {
      service::log(kProgram, "warning: listening on " + bind_address +
                                 " without a token: whoever reaches the port sees every topic "
                                 "(--token-file or $VDR_VIZ_TOKEN)");
    }
    service::log(kProgram, "viewer at http://" + shown_host(bind_address) + ":" +
                               std::to_string(server.port()) + "/" +
                               (token.empty() ? "" : " (token required: open /?token=<token>)"));

    auto last_report = std::chrono::steady_clock::now();
    while (!dds::sleep_or_shutdown(kTopicStatsPeriod)) {
      exporter.publish_topic_stats(static_cast<std::int64_t>(service::now_ns()));
      if (report_period_s > 0 && std::chrono::steady_clock::now() - last_report >=
                                     std::chrono::duration<double>(report_period_s)) {
        last_report = std::chrono::steady_clock::now();
        service::log(kProgram, client_line(hub.stats()));
      }
    }
    server.stop();
    const viz::HubTotals t = hub.totals();
    std::ostringstream line;
    line << "summary: clients=" << t.clients << " published=" << t.published
         << " sent=" << t.sent_frames << " replaced=" << t.replaced << " dropped=" << t.dropped;
    service::log(kProgram, line.str());
  } catch (const std::exception& e) {
    service::log(kProgram, std::string("error: ") + e.what());
    return 1;
  }
  return 0;
}
