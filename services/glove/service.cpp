// vdr-glove: reads a glove source (recorded replay, scripted scenario, live
// UDP, closed-loop operator model) and publishes HandCommand at a fixed rate
// on absolute deadlines. The operator model perceives the ContactForces and
// GraspStatus this participant receives (across the space link, when the
// virtual environment runs in the other segment).

#include "conversions.hpp"
#include "progress.hpp"

#include <vdr/cli/checks.hpp>
#include <vdr/dds/shutdown.hpp>
#include <vdr/glove/error.hpp>
#include <vdr/glove/mapping.hpp>
#include <vdr/glove/operator_source.hpp>
#include <vdr/glove/perception_inbox.hpp>
#include <vdr/glove/replay_source.hpp>
#include <vdr/glove/scenario_source.hpp>
#include <vdr/glove/udp_source.hpp>
#include <vdr/model/hand_description.hpp>
#include <vdr/model/model.hpp>
#include <vdr/service/package_path_option.hpp>
#include <vdr/service/service.hpp>
#include <vdr/topics/topics.hpp>

#include <vdr_idl/force.h>
#include <vdr_idl/grasp.h>

#include <time.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <iomanip>
#include <limits>
#include <memory>
#include <mutex>
#include <optional>
#include <sstream>
#include <vector>

namespace {

struct Options {
  std::string source;
  std::string scenario;
  std::string operator_file;
  std::string recording;
  std::string calibration;
  std::string mapping;
  std::string hand;
  std::string udp_address{"127.0.0.1"};
  int udp_port{9870};
  double rate_hz{100.0};
  double duration_s{0.0};
  double time_scale{1.0};
  int wait_readers{0};
  double wait_timeout_s{10.0};
  double report_period_s{1.0};
  // nullopt: kLingerS plus two round trips of the participant's link.
  std::optional<double> linger_s;
  std::string state_file;
};

constexpr double kLingerS = 2.0;

// How long the readers get to acknowledge at the natural end. Across a space
// link an acknowledgement takes a round trip, and a sample lost near the end
// one more (the reader's negative acknowledgement, then the repair): a fixed
// 2 s cut off the last commands of a Moon-link run (2.56 s round trip).
double linger_for(const std::optional<vdr::link::LinkConfig>& link) {
  if (!link) return kLingerS;
  const double round_trip_s = 2.0 * (link->one_way_delay_s + link->jitter_s);
  return kLingerS + 2.0 * round_trip_s;
}

std::unique_ptr<vdr::glove::Source> make_source(const Options& o) {
  using namespace vdr::glove;
  if (o.source == "scenario") {
    if (o.scenario.empty()) throw GloveError("--source scenario needs --scenario FILE");
    return std::make_unique<ScenarioSource>(ScenarioSource::from_yaml_file(o.scenario));
  }
  if (o.source == "operator") {
    if (o.operator_file.empty()) throw GloveError("--source operator needs --operator FILE");
    return std::make_unique<OperatorSource>(OperatorSource::from_yaml_file(o.operator_file));
  }
  if (o.calibration.empty() || o.mapping.empty()) {
    throw GloveError("--source " + o.source + " needs --calibration FILE and --mapping FILE");
  }
  GloveModel model(Calibration::from_yaml_file(o.calibration), Mapping::from_yaml_file(o.mapping));
  if (o.source == "replay") {
    if (o.recording.empty()) throw GloveError("--source replay needs --recording FILE");
    return std::make_unique<ReplaySource>(
        ReplaySource::from_csv_file(o.recording, std::move(model)));
  }
  UdpOptions udp;
  udp.address = o.udp_address;
  udp.port = static_cast<std::uint16_t>(o.udp_port);
  return std::make_unique<UdpSource>(std::move(model), udp);
}

timespec add_ns(timespec t, std::int64_t ns) {
  t.tv_sec += static_cast<time_t>(ns / 1'000'000'000LL);
  t.tv_nsec += static_cast<long>(ns % 1'000'000'000LL);
  if (t.tv_nsec >= 1'000'000'000L) {
    t.tv_nsec -= 1'000'000'000L;
    ++t.tv_sec;
  }
  return t;
}

std::int64_t diff_ns(const timespec& a, const timespec& b) {
  return (static_cast<std::int64_t>(a.tv_sec) - b.tv_sec) * 1'000'000'000LL +
         (a.tv_nsec - b.tv_nsec);
}

// With --hand: the description's glove mapping unless --mapping names one,
// and the joints the source will publish checked against the hand's actuated
// joints, so that a mapping for another hand stops here rather than have
// every command refused downstream.
void check_hand(Options& o, vdr::service::Service& svc) {
  using vdr::glove::GloveError;
  if (o.hand.empty()) return;
  const vdr::model::Model hand = vdr::model::Model::from_urdf_file(o.hand);
  const vdr::model::HandDescription description = vdr::model::find_hand_description(hand);
  const bool mapped = o.source == "replay" || o.source == "udp";
  if (mapped && o.mapping.empty()) {
    if (description.glove_mapping.empty()) {
      throw GloveError("--source " + o.source + " needs --mapping FILE: " +
                       (description.derived ? "the hand " + o.hand + " has no description"
                                            : description.source + " names no glove_mapping"));
    }
    o.mapping = description.glove_mapping;
    svc.log("mapping " + o.mapping + " (glove_mapping of " + description.source + ")");
  }
  std::vector<std::string> joints;
  std::string from;
  if (mapped && !o.mapping.empty()) {
    joints = vdr::glove::Mapping::from_yaml_file(o.mapping).joints();
    from = o.mapping;
  } else if (o.source == "scenario" && !o.scenario.empty()) {
    joints = vdr::glove::ScenarioSource::from_yaml_file(o.scenario).joints();
    from = o.scenario;
  }
  for (const std::string& joint : joints) {
    const int index = hand.joint_index(joint);
    if (index < 0) {
      throw GloveError(from + ": joint '" + joint + "' is not a joint of " + o.hand);
    }
    if (hand.joints()[static_cast<std::size_t>(index)].q_index < 0) {
      throw GloveError(from + ": joint '" + joint + "' of " + o.hand +
                       " is fixed or follows another (<mimic>): it takes no command");
    }
  }
}

}  // namespace

namespace vdr::glove_service {

// The whole service; main.cpp calls it, and vdr-compose runs it in a thread
// beside others (docs/performance.md, "Composition").
int run(int argc, char** argv) {
  service::Service svc("glove", "Glove service: a glove source -> HandCommand at a fixed rate.");
  CLI::App& app = svc.cli();
  Options o;
  app.add_option("--source", o.source, "scenario | replay | udp | operator")
      ->required()
      ->check(CLI::IsMember({"scenario", "replay", "udp", "operator"}));
  app.add_option("--scenario", o.scenario, "Scenario file (YAML), for --source scenario")
      ->check(CLI::ExistingFile);
  app.add_option("--operator", o.operator_file,
                 "Operator model parameters (YAML, docs/operator_model.md), for --source operator")
      ->check(CLI::ExistingFile);
  app.add_option("--recording", o.recording, "Recorded glove CSV, for --source replay")
      ->check(CLI::ExistingFile);
  app.add_option("--calibration", o.calibration, "Per-sensor calibration (YAML), replay and udp")
      ->check(CLI::ExistingFile);
  app.add_option("--mapping", o.mapping,
                 "Channel-to-joint mapping (YAML), replay and udp; default with --hand: the "
                 "hand description's glove_mapping")
      ->check(CLI::ExistingFile);
  app.add_option("--hand", o.hand,
                 "Hand URDF the commands are for: every joint the source publishes must be one "
                 "of its actuated joints (checked at start); its description "
                 "(<hand>.hand.yaml) gives the default --mapping")
      ->check(CLI::ExistingFile);
  vdr::service::add_package_path_option(app);
  app.add_option("--udp-address", o.udp_address, "Address to bind, for --source udp")
      ->capture_default_str();
  app.add_option("--udp-port", o.udp_port, "UDP port, for --source udp (0: any free port)")
      ->check(CLI::Range(0, 65535))
      ->capture_default_str();
  app.add_option("--rate", o.rate_hz, "Publish rate, Hz (the paper's t = 0.01 s is 100 Hz)")
      ->check(cli::finite_range(1.0, 5000.0))
      ->capture_default_str();
  app.add_option("--duration", o.duration_s,
                 "Stop after this many seconds (0: the end of a scenario or recording; a live "
                 "source runs until SIGINT/SIGTERM)")
      ->check(cli::finite_range(0.0, cli::kMaxSeconds));
  app.add_option("--time-scale", o.time_scale,
                 "Play a scenario or recording this many times slower (2: half speed), e.g. to "
                 "hold a grasp at a high rate for a long run; not for live or closed-loop sources")
      ->check(cli::finite_range(0.01, 1000.0))
      ->capture_default_str();
  app.add_option(
         "--wait-readers", o.wait_readers,
         "Before the first sample, wait until this many readers match HandCommand (and, "
         "for --source operator, until ContactForces and GraspStatus have a writer). Counts "
         "readers Fast DDS matched: a foreign reader that refused our writer counts too "
         "(docs/glove.md)")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--wait-timeout", o.wait_timeout_s, "Seconds to wait for --wait-readers")
      ->check(cli::finite_positive(cli::kMaxSeconds))
      ->capture_default_str();
  app.add_option("--report-period", o.report_period_s, "Seconds between status lines (0: none)")
      ->check(cli::finite_range(0.0, cli::kMaxSeconds))
      ->capture_default_str();
  app.add_option("--linger", o.linger_s,
                 "At the end, seconds to wait for readers to acknowledge (reliable QoS). "
                 "Default: 2, plus two round trips of the space link when the glove is on one "
                 "(Moon: 7.2)")
      ->check(cli::finite_range(0.0, cli::kMaxSeconds));
  app.add_option("--state-file", o.state_file,
                 "Progress of the run, rewritten every tick: a glove started again with it "
                 "resumes a scenario or recording on the same timeline, with the sequence "
                 "numbers going on (docs/reliability.md)");
  if (const int code = svc.parse(argc, argv); code >= 0) return code;

  return svc.run([&] {
    check_hand(o, svc);
    auto source = make_source(o);
    auto* const operator_model = dynamic_cast<glove::OperatorSource*>(source.get());
    // The operator's length is known only once it has finished: read it every tick.
    if (o.time_scale != 1.0 && o.source != "scenario" && o.source != "replay") {
      throw glove::GloveError("--time-scale applies to --source scenario or replay, not " +
                              o.source);
    }
    const auto duration_s = [&] {
      return o.duration_s > 0 ? o.duration_s : source->duration_s() * o.time_scale;
    };
    svc.log(source->describe());

    service::Output<msg::HandCommand> writer(svc, topics::kHandCommand);
    glove::PerceptionInbox inbox;
    std::unique_ptr<service::Listener<msg::ContactForces>> forces_reader;
    std::unique_ptr<service::Listener<msg::GraspStatus>> status_reader;
    if (operator_model) {
      const glove::OperatorConfig& config = operator_model->config();
      forces_reader = std::make_unique<service::Listener<msg::ContactForces>>(
          svc, topics::kContactForces,
          [&inbox, &config](const msg::ContactForces& s, const dds::SampleInfo&) {
            inbox.add(s.header().source_stamp_ns(),
                      fingertip_force_n(s, config.object, config.fingertip_links), std::nullopt);
          });
      status_reader = std::make_unique<service::Listener<msg::GraspStatus>>(
          svc, topics::kGraspStatus,
          [&inbox, &config](const msg::GraspStatus& s, const dds::SampleInfo&) {
            if (s.object() != config.object) return;
            inbox.add(s.header().source_stamp_ns(), std::nullopt, s.attached());
          });
    }
    const auto wait_timeout = std::chrono::milliseconds(static_cast<long>(o.wait_timeout_s * 1000));
    if (o.wait_readers > 0 && !writer.writer().wait_for_readers(o.wait_readers, wait_timeout)) {
      throw glove::GloveError(
          std::to_string(writer.stats().matched_readers) + " of " + std::to_string(o.wait_readers) +
          " readers matched HandCommand within " + std::to_string(o.wait_timeout_s) + " s");
    }
    // The operator closes its loop through the force and grasp stages: do not
    // start before their feedback can arrive.
    if (operator_model && o.wait_readers > 0) {
      const bool forces_up = forces_reader->reader().wait_for_writers(1, wait_timeout);
      const bool status_up = forces_up && status_reader->reader().wait_for_writers(1, wait_timeout);
      if (!status_up) {
        throw glove::GloveError(std::string("no ") +
                                (forces_up ? topics::kGraspStatus : topics::kContactForces) +
                                " writer matched within " + std::to_string(o.wait_timeout_s) +
                                " s: the operator would perceive nothing");
      }
    }
    {
      std::ostringstream line;
      line << "publishing " << topics::kHandCommand << " at " << o.rate_hz << " Hz on domain "
           << svc.participant().domain_id();
      svc.log(line.str());
    }

    // Absolute deadlines: tick k is due at start + k * period, so the period
    // never drifts. A tick that is late by more than a period is skipped, not
    // made up in a burst.
    const auto period_ns = static_cast<std::int64_t>(std::llround(1e9 / o.rate_hz));
    timespec start{};
    clock_gettime(CLOCK_MONOTONIC, &start);
    // Source stamps are the ticks' nominal times on the system clock, so the
    // force stage sees exact steps of 1/rate whatever the scheduling jitter.
    std::uint64_t start_system_ns = service::now_ns();

    // A run this process takes up where a killed one left it (progress.hpp).
    const char* run_id_env = std::getenv("VDR_RUN_ID");
    const std::string run_id = run_id_env ? run_id_env : "";
    std::optional<GloveProgress> resumed;
    if (!o.state_file.empty()) resumed = ProgressFile::read(o.state_file);
    if (resumed && (resumed->run_id != run_id || resumed->source != o.source ||
                    resumed->period_ns != period_ns)) {
      svc.log("starting afresh: " + o.state_file + " is the progress of another run (run '" +
              resumed->run_id + "', source " + resumed->source + ", period " +
              std::to_string(resumed->period_ns) + " ns)");
      resumed.reset();
    }
    if (resumed && operator_model) {
      // Its perception and phase died with the process; replaying it from the
      // start would close the hand on a grasp already in progress.
      svc.log(
          "ending: the operator model cannot resume (its closed-loop state died with the "
          "process that published sample " +
          std::to_string(resumed->sequence) + ")");
      svc.finish();
      return;
    }
    std::uint64_t sequence = 0, skipped = 0, no_sample = 0;
    std::int64_t tick = 0;
    if (resumed) {
      sequence = resumed->sequence;
      if (o.source != "udp") {
        // The same timeline: tick 0 keeps its stamp; the ticks due while the
        // glove was down are skipped.
        const auto behind_ns =
            static_cast<std::int64_t>(service::now_ns() - resumed->start_system_ns);
        start_system_ns = resumed->start_system_ns;
        const std::int64_t now_mono =
            static_cast<std::int64_t>(start.tv_sec) * 1'000'000'000LL + start.tv_nsec;
        const std::int64_t start_mono = std::max<std::int64_t>(0, now_mono - behind_ns);
        start.tv_sec = static_cast<time_t>(start_mono / 1'000'000'000LL);
        start.tv_nsec = static_cast<long>(start_mono % 1'000'000'000LL);
        tick = std::max(resumed->tick + 1, behind_ns / period_ns + 1);
        skipped = static_cast<std::uint64_t>(tick - resumed->tick - 1);
      }
      std::ostringstream line;
      line << "resumed from " << o.state_file << ": sample " << sequence + 1
           << " next, at t=" << std::fixed << std::setprecision(3)
           << static_cast<double>(tick * period_ns) * 1e-9 << " s of the " << o.source << " ("
           << skipped << " ticks missed while down)";
      svc.log(line.str());
    }
    std::optional<ProgressFile> progress;
    if (!o.state_file.empty()) progress.emplace(o.state_file);
    std::uint64_t progress_failures = 0;
    inbox.start(static_cast<std::int64_t>(start.tv_sec) * 1'000'000'000LL + start.tv_nsec,
                start_system_ns);
    const double period_s = static_cast<double>(period_ns) * 1e-9;
    // Index of the last tick within the source, whose time is <= its duration.
    const auto last_tick = [&] {
      const double d = duration_s();
      return std::isfinite(d) ? static_cast<std::int64_t>(std::floor((d + 1e-9) / period_s))
                              : std::numeric_limits<std::int64_t>::max() - 1;
    };
    msg::HandCommand command;
    auto last_report = std::chrono::steady_clock::now();
    std::uint64_t published_at_report = sequence;
    std::size_t phases_logged = 0;
    const auto log_phases = [&] {
      if (!operator_model) return;
      const auto& history = operator_model->history();
      for (; phases_logged < history.size(); ++phases_logged) {
        const auto& change = history[phases_logged];
        std::ostringstream line;
        line << std::fixed << std::setprecision(3) << "operator t=" << change.time_s
             << " s: " << glove::to_string(change.phase) << " (" << change.reason << ")";
        svc.log(line.str());
      }
    };
    for (;;) {
      const double t_s = static_cast<double>(tick) * period_s;
      if (tick > last_tick()) break;
      const timespec due = add_ns(start, tick * period_ns);
      while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &due, nullptr) == EINTR) {
        if (dds::shutdown_requested()) break;
      }
      if (svc.stopping()) break;
      if (operator_model) inbox.drain_into(*operator_model);
      if (auto sample = source->sample_at(t_s / o.time_scale)) {
        to_hand_command(*sample, svc.source_id(), ++sequence,
                        start_system_ns + static_cast<std::uint64_t>(tick * period_ns),
                        service::now_ns(), command);
        writer.write(command);
        if (progress &&
            !progress->write({run_id, o.source, start_system_ns, period_ns, tick, sequence}) &&
            progress_failures++ == 0) {
          svc.log("warning: " + o.state_file + ": cannot write the progress: " +
                  std::strerror(errno) + " (a restart would begin the run again)");
        }
      } else {
        ++no_sample;
      }
      log_phases();
      timespec now{};
      clock_gettime(CLOCK_MONOTONIC, &now);
      const std::int64_t next = diff_ns(now, start) / period_ns + 1;
      // Ticks that were due while this one was late; those past the end of
      // the source were never due, so they are not counted.
      skipped += static_cast<std::uint64_t>(
          std::max<std::int64_t>(0, std::min(next, last_tick() + 1) - tick - 1));
      tick = std::max(tick + 1, next);

      const auto wall = std::chrono::steady_clock::now();
      const std::chrono::duration<double> since = wall - last_report;
      if (o.report_period_s > 0 && since.count() >= o.report_period_s) {
        std::ostringstream line;
        line << std::fixed << std::setprecision(1) << "t=" << t_s << " s, seq " << sequence << ", "
             << static_cast<double>(sequence - published_at_report) / since.count()
             << " Hz, readers " << writer.stats().matched_readers << ", rejected "
             << source->rejects().to_string();
        svc.log(line.str());
        last_report = wall;
        published_at_report = sequence;
      }
    }
    log_phases();
    svc.summary([&] {
      std::ostringstream line;
      line << "published=" << sequence << " skipped_ticks=" << skipped
           << " without_sample=" << no_sample << " rejected=" << source->rejects().total() << " ("
           << source->rejects().to_string() << ")";
      if (operator_model) {
        double lift_s = std::numeric_limits<double>::quiet_NaN();
        for (const auto& change : operator_model->history()) {
          if (change.phase == glove::OperatorPhase::kLift) lift_s = change.time_s;
        }
        line << " operator=" << glove::to_string(operator_model->outcome())
             << " stop_closure=" << operator_model->stop_closure()
             << " feedback_delay_p50_s=" << inbox.median_delay_s() << " lift_s=" << lift_s
             << " start_stamp_ns=" << start_system_ns;
      }
      return line.str();
    });
    // At the natural end the readers get --linger to acknowledge; after a
    // shutdown request, what is left of the exit budget.
    if (dds::shutdown_requested()) {
      svc.finish();
    } else {
      const double linger_s = o.linger_s.value_or(linger_for(svc.participant().link()));
      svc.finish(std::chrono::milliseconds(static_cast<long>(linger_s * 1000)));
    }
  });
}

}  // namespace vdr::glove_service
