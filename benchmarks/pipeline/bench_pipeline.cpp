// bench_pipeline: the whole pipeline against raw Fast DDS, interleaved in one
// run (docs/performance.md, "Pipeline").
//
// For each rate and QoS class it runs, one after the other:
//   raw       one hop of Fast DDS alone: this process writes the HandState
//             that kinematics would publish (the shipped hand, 2768 bytes on
//             the wire) through the project's own DDS layer and profiles, and a
//             child process reads it; latency = reception - write stamp;
//   processes the §7.2 side grasp through glove -> kinematics -> collision ->
//             force -> grasp, one process each (the real binaries, with the
//             arguments of deploy/deployments/grasp.yaml), and this process
//             reading GraspStatus: end to end = reception - the glove's publish
//             stamp, each hop from the stage stamps of the header;
//   composed  the same with the four stages in one vdr-compose process.
// With --security off,on each of them runs twice in a row, plain and under DDS
// Security (docs/security.md: every participant authenticated with its own
// identity from deploy/security/vdr-pki, HandState and the other command and
// state topics encrypted, the rest signed; the raw hop then carries
// vdr/HandState, encrypted, between a kinematics and an observer identity).
// The scenario is stretched (vdr-glove --time-scale) to the run's duration, so
// that the hand touches, grasps and carries the cylinder through the whole run.
// Per run it prints the delivered rate, lost and reordered samples, e2e
// p50/p99/p99.9, each hop, the ratio p99(e2e) / (hops x raw hop p99), CPU per
// sample and every process's peak RSS (VmHWM), and at the end the highest rate
// that held per class and mode.

#include <vdr/dds/dds.hpp>
#include <vdr/dds/shutdown.hpp>
#include <vdr/kinematics/forward_kinematics.hpp>
#include <vdr/launcher/process.hpp>
#include <vdr/model/model.hpp>
#include <vdr/service/common.hpp>
#include <vdr/stats/stats.hpp>
#include <vdr/topics/topics.hpp>

#include <vdr_idl/grasp.h>
#include <vdr_idl/hand.h>

#include "kinematics/conversions.hpp"

#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <map>
#include <mutex>
#include <nlohmann/json.hpp>
#include <optional>
#include <regex>
#include <sstream>
#include <thread>
#include <vector>

namespace fs = std::filesystem;
using namespace std::chrono_literals;

namespace {
constexpr const char* kProgram = "bench_pipeline";
// glove -> kinematics -> collision -> force -> grasp -> this reader.
constexpr int kHops = 5;
constexpr double kScenarioSeconds = 12.84;  // deploy/glove/scenario_cylinder.yaml

struct Options {
  std::vector<double> rates{100, 1000, 2000, 5000};
  std::vector<std::string> classes{"stream", "lockstep"};
  std::vector<std::string> modes{"raw", "processes", "composed"};
  std::vector<std::string> security{"off"};
  std::string pki;  // the vdr-pki directory of the secured runs
  double duration_s{10.0};
  int domain{105};
  std::string json_path;
  std::string work_dir;
  // Child role (internal): the raw hop's reader.
  std::string role;
  std::uint64_t expect{0};
};

// ------------------------------------------------------------ processes

using vdr::launcher::ChildProcess;

// A program of the run, with this process's environment; argv[0] is its path.
// `identity` non-empty: secured with that identity of `pki`.
std::unique_ptr<ChildProcess> start(const std::vector<std::string>& argv, const std::string& log,
                                    const std::string& pki = {}, const std::string& identity = {}) {
  auto env = vdr::launcher::current_environment();
  env.erase("VDR_SECURITY_DIR");
  env.erase("VDR_SECURITY_IDENTITY");
  if (!identity.empty()) {
    env["VDR_SECURITY_DIR"] = pki;
    env["VDR_SECURITY_IDENTITY"] = identity;
  }
  return std::make_unique<ChildProcess>(
      vdr::launcher::SpawnRequest{argv[0], argv, vdr::launcher::environment_entries(env), log});
}

// Peak resident set (VmHWM) in MB, and user + system CPU seconds, from /proc.
struct Usage {
  double hwm_mb{0.0};
  double cpu_s{0.0};
};
Usage usage_of(pid_t pid) {
  Usage u;
  std::ifstream status("/proc/" + std::to_string(pid) + "/status");
  for (std::string line; std::getline(status, line);) {
    if (line.rfind("VmHWM:", 0) == 0) u.hwm_mb = std::stod(line.substr(6)) / 1024.0;
  }
  std::ifstream stat("/proc/" + std::to_string(pid) + "/stat");
  std::string text((std::istreambuf_iterator<char>(stat)), std::istreambuf_iterator<char>());
  const auto close = text.rfind(')');
  if (close != std::string::npos) {
    std::istringstream rest(text.substr(close + 2));
    std::vector<std::string> f;
    for (std::string w; rest >> w;) f.push_back(w);
    // Fields 14 and 15 of stat (utime, stime) are 12 and 13 after the name.
    if (f.size() > 13) {
      u.cpu_s = (std::stod(f[11]) + std::stod(f[12])) / static_cast<double>(sysconf(_SC_CLK_TCK));
    }
  }
  return u;
}

// ------------------------------------------------------------ statistics

double percentile(std::vector<double>& v, double p) {
  return vdr::stats::percentile_in_place(v, p).value_or(std::nan(""));
}

// Samples as one reader saw them: sequence numbers and latencies in ms.
struct Stream {
  std::mutex mutex;
  std::vector<std::uint64_t> sequences;
  std::vector<double> e2e_ms;
  std::array<std::vector<double>, kHops> hop_ms;
  std::int64_t first_ns{0}, last_ns{0};

  void reserve(std::size_t n) {
    sequences.reserve(n);
    e2e_ms.reserve(n);
    for (auto& h : hop_ms) h.reserve(n);
  }
};

struct Figures {
  std::uint64_t received{0}, lost{0}, reordered{0};
  double rate_hz{0.0};
  double p50{0}, p99{0}, p999{0};
  std::array<double, kHops> hop_p50{}, hop_p99{};
};

Figures summarise(Stream& s, std::uint64_t published) {
  std::lock_guard<std::mutex> lock(s.mutex);
  Figures f;
  f.received = s.sequences.size();
  const vdr::stats::SequenceReport sequences = vdr::stats::check_sequences(s.sequences);
  f.reordered = sequences.counts.late;
  f.lost = published > sequences.distinct ? published - sequences.distinct : 0;
  if (f.received > 1 && s.last_ns > s.first_ns) {
    f.rate_hz =
        static_cast<double>(f.received - 1) / (static_cast<double>(s.last_ns - s.first_ns) * 1e-9);
  }
  f.p50 = percentile(s.e2e_ms, 0.50);
  f.p99 = percentile(s.e2e_ms, 0.99);
  f.p999 = percentile(s.e2e_ms, 0.999);
  for (int h = 0; h < kHops; ++h) {
    f.hop_p50[h] = percentile(s.hop_ms[h], 0.50);
    f.hop_p99[h] = percentile(s.hop_ms[h], 0.99);
  }
  return f;
}

double ms_between(std::uint64_t later_ns, std::uint64_t earlier_ns) {
  return (static_cast<double>(later_ns) - static_cast<double>(earlier_ns)) * 1e-6;
}

// ------------------------------------------------------------ runs

fs::path bin_dir() { return fs::read_symlink("/proc/self/exe").parent_path(); }

struct RunResult {
  std::string mode, qos;
  bool secured{false};
  double rate{0};
  std::uint64_t published{0};
  Figures figures;
  double raw_hop_p99{std::nan("")};
  double cpu_ms_per_sample{0};
  std::map<std::string, double> hwm_mb;
  bool holds{false};
  std::string note;
};

// `identity` empty: not secured.
vdr::dds::ParticipantConfig config(const Options& o, const std::string& name,
                                   const std::string& identity = {}) {
  vdr::dds::ParticipantConfig c;
  c.domain_id = o.domain;
  c.name = name;
  c.security = vdr::dds::SecurityConfig{identity.empty() ? std::string() : o.pki, identity};
  return c;
}

// Topic of the raw hop: its own, or vdr/HandState when secured (the permissions grant the
// project's topics only).
std::string raw_topic(bool secured) {
  return secured ? vdr::topics::kHandState : "bench/HandState";
}

vdr::msg::HandState kinematics_output(const vdr::model::Model& hand) {
  vdr::kinematics::Workspace ws(hand);
  Eigen::VectorXd q = 0.5 * (hand.lower_limits() + hand.upper_limits());
  vdr::kinematics::forward_kinematics(hand, Eigen::Isometry3d::Identity(), q, ws);
  std::vector<bool> clamped(static_cast<std::size_t>(hand.num_positions()), false);
  vdr::msg::HandState state;
  state.source_id("kinematics");
  vdr::kinematics_service::to_hand_state(hand, ws, clamped, state);
  return state;
}

// The raw hop's reader (a child process): prints its figures as JSON.
int raw_sink(const Options& o) {
  vdr::dds::install_shutdown_handlers();
  const auto qos = *vdr::dds::qos_class_from_string(o.classes.at(0));
  Stream s;
  s.reserve(o.expect);
  const bool secured = !o.pki.empty();
  vdr::dds::Participant p(config(o, "bench-raw-sink", secured ? "bench" : ""));
  vdr::dds::Reader<vdr::msg::HandState> reader(
      p, raw_topic(secured), qos, [&](const vdr::msg::HandState& m, const vdr::dds::SampleInfo& i) {
        std::lock_guard<std::mutex> lock(s.mutex);
        if (s.sequences.empty()) s.first_ns = i.reception_stamp_ns;
        s.last_ns = i.reception_stamp_ns;
        s.sequences.push_back(m.header().sequence_number());
        s.e2e_ms.push_back(static_cast<double>(i.reception_stamp_ns - i.source_stamp_ns) * 1e-6);
      });
  while (!vdr::dds::shutdown_requested()) std::this_thread::sleep_for(5ms);
  Figures f = summarise(s, o.expect);
  std::cout
      << nlohmann::json{{"received", f.received}, {"lost", f.lost}, {"reordered", f.reordered},
                        {"rate_hz", f.rate_hz},   {"p50", f.p50},   {"p99", f.p99},
                        {"p999", f.p999}}
             .dump()
      << std::endl;
  return 0;
}

RunResult run_raw(const Options& o, const std::string& qos_name, double rate, bool secured,
                  const vdr::model::Model& hand) {
  RunResult r;
  r.mode = "raw";
  r.secured = secured;
  r.qos = qos_name;
  r.rate = rate;
  const auto qos = *vdr::dds::qos_class_from_string(qos_name);
  const auto n = static_cast<std::uint64_t>(std::llround(rate * o.duration_s));
  const std::string log = o.work_dir + "/raw-" + qos_name + "-" + std::to_string(int(rate)) +
                          (secured ? "-secured" : "") + ".log";
  std::vector<std::string> sink_argv{(bin_dir() / "bench_pipeline").string(),
                                     "--role",
                                     "raw-sink",
                                     "--classes",
                                     qos_name,
                                     "--domain",
                                     std::to_string(o.domain),
                                     "--expect",
                                     std::to_string(n)};
  if (secured) sink_argv.insert(sink_argv.end(), {"--pki", o.pki});
  const auto sink = start(sink_argv, log);
  vdr::dds::Participant p(config(o, "bench-raw-source", secured ? "kinematics" : ""));
  vdr::dds::Writer<vdr::msg::HandState> writer(p, raw_topic(secured), qos);
  if (!writer.wait_for_readers(1, 20s)) {
    r.note = "the raw reader did not match";
    return r;
  }
  std::this_thread::sleep_for(200ms);  // let the reader's side of discovery settle too
  vdr::msg::HandState state = kinematics_output(hand);
  const auto period = std::chrono::nanoseconds(static_cast<std::int64_t>(1e9 / rate));
  auto due = std::chrono::steady_clock::now();
  for (std::uint64_t i = 1; i <= n && !vdr::dds::shutdown_requested(); ++i) {
    std::this_thread::sleep_until(due);
    due += period;
    state.header().sequence_number(i);
    writer.write(state);
    ++r.published;
  }
  writer.wait_for_acknowledgments(5s);
  std::this_thread::sleep_for(300ms);
  const Usage u = usage_of(sink->pid());
  r.hwm_mb["raw reader"] = u.hwm_mb;
  sink->signal(SIGTERM);
  sink->wait_for(10s);
  const std::string text = sink->log();
  const auto brace = text.rfind('{');
  if (brace == std::string::npos) {
    r.note = "no figures from the raw reader: " + text.substr(0, 200);
    return r;
  }
  const auto j = nlohmann::json::parse(text.substr(brace));
  r.figures.received = j["received"];
  r.figures.lost = j["lost"];
  r.figures.reordered = j["reordered"];
  r.figures.rate_hz = j["rate_hz"];
  r.figures.p50 = j["p50"];
  r.figures.p99 = j["p99"];
  r.figures.p999 = j["p999"];
  r.cpu_ms_per_sample =
      u.cpu_s * 1e3 / static_cast<double>(std::max<std::uint64_t>(1, r.published));
  return r;
}

std::vector<std::string> stage_args(const std::string& stage, const std::string& qos) {
  const std::string d = VDR_SOURCE_DIR "/deploy";
  const std::string models = d + "/models";
  if (stage == "kinematics")
    return {"--model", models + "/vdr_hand.urdf", "--qos", qos, "--report-period", "0"};
  if (stage == "collision")
    return {"--scene", d + "/scenes/cylinder_on_table.yaml", "--models-dir", models, "--qos", qos};
  if (stage == "force")
    return {"--object", models + "/cylinder.urdf", "--config", d + "/config/force.yaml", "--qos",
            qos};
  return {"--scene",      d + "/scenes/cylinder_on_table.yaml",
          "--models-dir", models,
          "--config",     d + "/config/grasp.yaml",
          "--qos",        qos};
}

RunResult run_pipeline(const Options& o, const std::string& mode, const std::string& qos_name,
                       double rate, bool secured) {
  RunResult r;
  r.mode = mode;
  r.secured = secured;
  const std::string pki = secured ? o.pki : std::string();
  const auto id = [&](const std::string& identity) { return secured ? identity : std::string(); };
  r.qos = qos_name;
  r.rate = rate;
  const auto qos = *vdr::dds::qos_class_from_string(qos_name);
  const std::string tag =
      mode + "-" + qos_name + "-" + std::to_string(int(rate)) + (secured ? "-secured" : "");
  const std::vector<std::string> stages{"grasp", "force", "collision", "kinematics"};
  const std::string domain = std::to_string(o.domain);
  std::vector<std::unique_ptr<ChildProcess>> children;
  std::vector<std::string> names;
  if (mode == "composed") {
    std::vector<std::string> argv{(bin_dir() / "vdr-compose").string()};
    for (const auto& s : stages) {
      if (argv.size() > 1) argv.push_back("+");
      argv.push_back(s);
      for (auto& a : stage_args(s, qos_name)) argv.push_back(a);
      argv.push_back("--domain");
      argv.push_back(domain);
    }
    children.push_back(start(argv, o.work_dir + "/" + tag + "-stages.log", pki, id("stages")));
    names.push_back("stages (composed)");
  } else {
    for (const auto& s : stages) {
      std::vector<std::string> argv{(bin_dir() / ("vdr-" + s)).string()};
      for (auto& a : stage_args(s, qos_name)) argv.push_back(a);
      argv.push_back("--domain");
      argv.push_back(domain);
      // The services' default, --dispatch auto, handles stream inputs on the
      // receive thread (docs/architecture.md, "Dispatch"); this mode keeps them
      // on the services' own threads, for the comparison.
      if (mode == "processes-thread") {
        argv.push_back("--dispatch");
        argv.push_back("thread");
      }
      children.push_back(start(argv, o.work_dir + "/" + tag + "-" + s + ".log", pki, id(s)));
      names.push_back(s);
    }
  }

  Stream s;
  const auto expected = static_cast<std::size_t>(rate * o.duration_s) + 1;
  s.reserve(expected);
  vdr::dds::Participant p(config(o, "bench-pipeline-sink", id("bench")));
  vdr::dds::Reader<vdr::msg::GraspStatus> status(
      p, vdr::topics::kGraspStatus, qos,
      [&](const vdr::msg::GraspStatus& m, const vdr::dds::SampleInfo& i) {
        const auto& h = m.header();
        const auto& st = h.stages();
        std::lock_guard<std::mutex> lock(s.mutex);
        if (s.sequences.empty()) s.first_ns = i.reception_stamp_ns;
        s.last_ns = i.reception_stamp_ns;
        s.sequences.push_back(h.sequence_number());
        const auto recv = static_cast<std::uint64_t>(i.reception_stamp_ns);
        s.e2e_ms.push_back(ms_between(recv, st.glove_ns()));
        s.hop_ms[0].push_back(ms_between(st.kinematics_ns(), st.glove_ns()));
        s.hop_ms[1].push_back(ms_between(st.collision_ns(), st.kinematics_ns()));
        s.hop_ms[2].push_back(ms_between(st.force_ns(), st.collision_ns()));
        s.hop_ms[3].push_back(ms_between(st.grasp_ns(), st.force_ns()));
        s.hop_ms[4].push_back(ms_between(recv, st.grasp_ns()));
      });
  if (!status.wait_for_writers(1, 30s)) {
    r.note = "the grasp stage did not come up";
    return r;
  }
  // Gate: the glove waits for two HandCommand readers, kinematics and this
  // one, created once the last stage is up, so the whole loop runs from the
  // first sample.
  vdr::dds::Reader<vdr::msg::HandCommand> gate(p, vdr::topics::kHandCommand,
                                               vdr::dds::QosClass::kMonitor);
  std::ostringstream scale;
  scale << o.duration_s / kScenarioSeconds;
  std::ostringstream rate_text;
  rate_text << rate;
  const auto glove =
      start({(bin_dir() / "vdr-glove").string(), "--source", "scenario", "--scenario",
             VDR_SOURCE_DIR "/deploy/glove/scenario_cylinder.yaml", "--rate", rate_text.str(),
             "--time-scale", scale.str(), "--qos", qos_name, "--wait-readers", "2",
             "--wait-timeout", "30", "--report-period", "0", "--domain", domain},
            o.work_dir + "/" + tag + "-glove.log", pki, id("glove"));

  const auto glove_end =
      glove->wait_for(std::chrono::milliseconds(static_cast<long>((o.duration_s + 60.0) * 1000.0)));
  const std::regex summary("summary: published=([0-9]+) skipped_ticks=([0-9]+)");
  std::smatch m;
  const std::string glove_log = glove->log();
  if (!glove_end || !std::regex_search(glove_log, m, summary)) {
    r.note = "the glove did not finish: " + glove_log.substr(0, 300);
    return r;
  }
  r.published = std::stoull(m[1]);
  const std::uint64_t skipped = std::stoull(m[2]);
  // Wait for the pipeline to drain: every sample, or 3 s without progress.
  std::size_t last = 0;
  auto quiet_since = std::chrono::steady_clock::now();
  for (;;) {
    std::size_t now;
    {
      std::lock_guard<std::mutex> lock(s.mutex);
      now = s.sequences.size();
    }
    if (now >= r.published) break;
    if (now != last) {
      last = now;
      quiet_since = std::chrono::steady_clock::now();
    } else if (std::chrono::steady_clock::now() - quiet_since > 3s) {
      break;
    }
    std::this_thread::sleep_for(20ms);
  }
  double cpu_s = 0.0;
  for (std::size_t i = 0; i < children.size(); ++i) {
    const Usage u = usage_of(children[i]->pid());
    r.hwm_mb[names[i]] = u.hwm_mb;
    cpu_s += u.cpu_s;
  }
  for (auto& c : children) c->stop(8s);
  r.figures = summarise(s, r.published);
  r.cpu_ms_per_sample = cpu_s * 1e3 / static_cast<double>(std::max<std::uint64_t>(1, r.published));
  if (skipped > 0) r.note = std::to_string(skipped) + " glove ticks skipped (late)";
  return r;
}

// A run holds its rate when it delivered (nearly) every tick at (nearly) the
// rate: lockstep loses nothing, stream at most 0.1 %; the glove skipped at most
// 0.1 % of its ticks; and the end-to-end p99 stayed under 10 periods + 5 ms,
// i.e. no backlog built up.
bool holds(const RunResult& r, double duration_s) {
  if (r.published == 0) return false;
  const double nominal = r.rate * duration_s;
  const double lost_fraction =
      static_cast<double>(r.figures.lost) / static_cast<double>(r.published);
  const bool lossless = r.qos == "lockstep" ? r.figures.lost == 0 : lost_fraction <= 1e-3;
  return lossless && static_cast<double>(r.published) >= 0.999 * nominal &&
         r.figures.p99 < 10.0 * 1e3 / r.rate + 5.0;
}

std::vector<double> parse_rates(const std::string& text) {
  std::vector<double> out;
  std::stringstream in(text);
  for (std::string item; std::getline(in, item, ',');) {
    std::size_t used = 0;
    double v = 0;
    try {
      v = std::stod(item, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used != item.size() || !(v >= 1.0 && v <= 5000.0)) {
      throw CLI::ValidationError("--rates", "'" + item + "' is not a rate in 1..5000 Hz");
    }
    out.push_back(v);
  }
  return out;
}

std::string fmt(double v, int precision = 3) {
  if (std::isnan(v)) return "-";
  std::ostringstream s;
  s << std::fixed << std::setprecision(precision) << v;
  return s.str();
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "Pipeline benchmark: raw Fast DDS one hop, the five-stage pipeline as processes, "
      "and composed, interleaved per rate and QoS class (docs/performance.md).",
      kProgram};
  Options o;
  std::string rates_text = "100,1000,2000,5000";
  app.add_option("--rates", rates_text, "Glove rates, Hz, comma-separated (1..5000)")
      ->capture_default_str();
  app.add_option("--classes", o.classes, "QoS classes of the stream topics: stream, lockstep")
      ->delimiter(',')
      ->check(CLI::IsMember({"stream", "lockstep"}));
  app.add_option("--modes", o.modes,
                 "What to run per rate: raw, processes, composed, processes-thread (processes "
                 "with --dispatch thread)")
      ->delimiter(',')
      ->check(CLI::IsMember({"raw", "processes", "composed", "processes-thread"}));
  app.add_option("--duration", o.duration_s, "Seconds per run (the scenario is stretched to it)")
      ->check(CLI::Range(1.0, 3600.0))
      ->capture_default_str();
  app.add_option("--domain", o.domain, "DDS domain of the runs")
      ->check(CLI::Range(0, 232))
      ->capture_default_str();
  app.add_option("--security", o.security,
                 "Per run: off (plain), on (DDS Security, docs/security.md), or off,on (both, "
                 "one after the other)")
      ->delimiter(',')
      ->check(CLI::IsMember({"off", "on"}))
      ->capture_default_str();
  app.add_option("--json", o.json_path, "Also write every run's figures to this file");
  app.add_option("--work-dir", o.work_dir,
                 "Folder for the processes' logs (default: a new one in /tmp)");
  app.add_option("--role", o.role)->group("");  // internal: the raw hop's reader
  app.add_option("--expect", o.expect)->group("");
  app.add_option("--pki", o.pki,
                 "With --security on: this deploy/security/vdr-pki directory (identities glove, "
                 "kinematics, collision, force, grasp, stages, bench) instead of a new one");
  try {
    app.parse(argc, argv);
    o.rates = parse_rates(rates_text);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }
  if (o.role == "raw-sink") return raw_sink(o);
  if (!o.role.empty()) {
    std::cerr << kProgram << ": unknown --role '" << o.role << "'\n";
    return 2;
  }
  vdr::dds::install_shutdown_handlers();
  if (o.work_dir.empty()) {
    char tmpl[] = "/tmp/bench-pipeline.XXXXXX";
    if (mkdtemp(tmpl) == nullptr) {
      std::cerr << kProgram << ": cannot create a folder in /tmp\n";
      return 1;
    }
    o.work_dir = tmpl;
  }
  fs::create_directories(o.work_dir);
  std::cerr << "[" << kProgram << "] logs in " << o.work_dir << "\n";
  if (o.pki.empty() && std::find(o.security.begin(), o.security.end(), "on") != o.security.end()) {
    // Identities named like the stages (vdr-compose's process: "stages"), this process's
    // readers ("bench") and the glove.
    o.pki = o.work_dir + "/pki";
    const auto pki =
        start({"/bin/bash", VDR_SOURCE_DIR "/deploy/security/vdr-pki", "--out", o.pki, "--quiet",
               "--identity", "glove=glove", "--identity", "kinematics=kinematics", "--identity",
               "collision=collision", "--identity", "force=force", "--identity", "grasp=grasp",
               "--identity", "stages=pipeline", "--identity", "bench=observer"},
              o.work_dir + "/pki.log");
    if (pki->wait_for(60s) != std::optional<int>(0)) {
      std::cerr << kProgram << ": vdr-pki failed:\n" << pki->log();
      return 1;
    }
  }

  const auto hand =
      vdr::model::Model::from_urdf_file(VDR_SOURCE_DIR "/deploy/models/vdr_hand.urdf");
  std::vector<RunResult> results;
  const std::size_t total = o.rates.size() * o.classes.size() * o.modes.size() * o.security.size();
  std::size_t done = 0;
  try {
    for (const double rate : o.rates) {
      for (const auto& qos : o.classes) {
        std::map<bool, double> raw_p99{{false, std::nan("")}, {true, std::nan("")}};
        for (const auto& mode : o.modes) {
          for (const auto& security : o.security) {
            if (vdr::dds::shutdown_requested()) break;
            const bool secured = security == "on";
            std::cerr << "[" << kProgram << "] " << ++done << "/" << total << ": " << mode << ", "
                      << qos << ", " << rate << " Hz, " << o.duration_s << " s"
                      << (secured ? ", secured" : "") << std::endl;
            RunResult r = mode == "raw" ? run_raw(o, qos, rate, secured, hand)
                                        : run_pipeline(o, mode, qos, rate, secured);
            if (mode == "raw") raw_p99[secured] = r.figures.p99;
            r.raw_hop_p99 = raw_p99[secured];
            r.holds = holds(r, o.duration_s);
            std::cerr << "[" << kProgram << "]   delivered " << fmt(r.figures.rate_hz, 1)
                      << " Hz, lost " << r.figures.lost << ", e2e p50/p99 " << fmt(r.figures.p50)
                      << "/" << fmt(r.figures.p99) << " ms" << (r.note.empty() ? "" : ", " + r.note)
                      << std::endl;
            results.push_back(std::move(r));
          }
        }
      }
    }
  } catch (const std::exception& e) {
    std::cerr << kProgram << ": " << e.what() << "\n";
    return 1;
  }

  std::cout << "\n"
            << std::left << std::setw(17) << "mode" << std::setw(9) << "qos" << std::setw(5)
            << "sec" << std::right << std::setw(6) << "Hz" << std::setw(10) << "got Hz"
            << std::setw(7) << "lost" << std::setw(6) << "reord" << std::setw(9) << "p50 ms"
            << std::setw(9) << "p99 ms" << std::setw(10) << "p99.9 ms" << std::setw(8) << "ratio"
            << std::setw(10) << "cpu ms/s" << std::setw(8) << "holds"
            << "  hops p50/p99 ms (glove>kin>col>force>grasp>reader); peak RSS MB\n";
  nlohmann::json all = nlohmann::json::array();
  for (const auto& r : results) {
    const auto& f = r.figures;
    const bool pipeline = r.mode != "raw";
    const double ratio = pipeline ? f.p99 / (kHops * r.raw_hop_p99) : std::nan("");
    std::cout << std::left << std::setw(17) << r.mode << std::setw(9) << r.qos << std::setw(5)
              << (r.secured ? "on" : "off") << std::right << std::setw(6) << r.rate << std::setw(10)
              << fmt(f.rate_hz, 1) << std::setw(7) << f.lost << std::setw(6) << f.reordered
              << std::setw(9) << fmt(f.p50) << std::setw(9) << fmt(f.p99) << std::setw(10)
              << fmt(f.p999) << std::setw(8) << fmt(ratio, 2) << std::setw(10)
              << fmt(r.cpu_ms_per_sample, 4) << std::setw(8) << (r.holds ? "yes" : "no") << "  ";
    if (pipeline) {
      for (int h = 0; h < kHops; ++h) {
        std::cout << (h ? " " : "") << fmt(f.hop_p50[h]) << "/" << fmt(f.hop_p99[h]);
      }
      std::cout << ";";
    }
    for (const auto& [name, mb] : r.hwm_mb) std::cout << " " << name << " " << fmt(mb, 1);
    if (!r.note.empty()) std::cout << " (" << r.note << ")";
    std::cout << "\n";
    nlohmann::json j{{"mode", r.mode},
                     {"qos", r.qos},
                     {"security", r.secured},
                     {"rate_hz", r.rate},
                     {"duration_s", o.duration_s},
                     {"published", r.published},
                     {"received", f.received},
                     {"delivered_hz", f.rate_hz},
                     {"lost", f.lost},
                     {"reordered", f.reordered},
                     {"e2e_ms", {{"p50", f.p50}, {"p99", f.p99}, {"p999", f.p999}}},
                     {"raw_hop_p99_ms", r.raw_hop_p99},
                     {"cpu_ms_per_sample", r.cpu_ms_per_sample},
                     {"peak_rss_mb", r.hwm_mb},
                     {"holds", r.holds},
                     {"note", r.note}};
    if (pipeline) {
      j["ratio_p99_to_hops_x_raw_p99"] = ratio;
      j["hops_ms"] = nlohmann::json::array();
      for (int h = 0; h < kHops; ++h) {
        j["hops_ms"].push_back({{"p50", f.hop_p50[h]}, {"p99", f.hop_p99[h]}});
      }
    }
    all.push_back(j);
  }
  std::cout << "\nhighest rate that holds (lockstep: 0 lost; stream: <= 0.1 % lost; no backlog):\n";
  for (const auto& mode : o.modes) {
    if (mode == "raw") continue;
    for (const auto& qos : o.classes) {
      for (const auto& security : o.security) {
        double best = 0;
        for (const auto& r : results) {
          if (r.mode == mode && r.qos == qos && r.secured == (security == "on") && r.holds)
            best = std::max(best, r.rate);
        }
        std::cout << "  " << std::left << std::setw(17) << mode << std::setw(9) << qos
                  << std::setw(5) << security
                  << (best > 0 ? fmt(best, 0) + " Hz" : std::string("none of the rates")) << "\n";
      }
    }
  }
  if (!o.json_path.empty()) {
    std::ofstream out(o.json_path);
    out << all.dump(2) << "\n";
    if (!out) {
      std::cerr << kProgram << ": cannot write " << o.json_path << "\n";
      return 1;
    }
  }
  return 0;
}
