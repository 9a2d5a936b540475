#pragma once
// The service skeleton: what every service of the pipeline does the same way
// (docs/architecture.md, "The service skeleton"). A service's run() is its
// declaration — its own options, the library objects it drives, its inputs
// and outputs, its report — and the skeleton does the rest: the shared DDS
// options, the participant, the wake-up (a WaitSet with a guard condition
// for shutdown, no polling), the drain at the end, the acknowledgements
// within the exit budget, the summary line, and errors as messages:
//
//   service::Service svc("kinematics", "Kinematics service: ...");
//   svc.cli().add_option("--model", model_path, "Hand URDF")->required();
//   if (const int code = svc.parse(argc, argv); code >= 0) return code;
//   return svc.run([&] {
//     const model::Model hand = model::Model::from_urdf_file(model_path);
//     service::Output<msg::HandState> states(svc, topics::kHandState);
//     service::Input<msg::HandCommand> commands(svc, topics::kHandCommand,
//                                               [&](const msg::HandCommand& c) { ... });
//     svc.summary([&] { return "processed=" + ...; });
//     svc.spin();
//   });
//
// Inputs, listeners and outputs are objects of run()'s body, declared after
// what their handlers use, so they are gone before it is.

#include <vdr/dds/dds.hpp>
#include <vdr/service/common.hpp>

#include <CLI/CLI.hpp>

#include <atomic>
#include <chrono>
#include <exception>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

namespace vdr::service {

class Service;

namespace detail {
// What the skeleton needs of an Input<T> and an Output<T>, whatever T.
class InputBase {
 public:
  virtual ~InputBase() = default;
  // Takes and handles at most one sample; false when none was there, and
  // always once the input listens (its samples are handled as they arrive).
  virtual bool handle_one() = 0;
  // From now on each sample is handled on the middleware's thread, under the
  // service's dispatch lock (Service::dispatch_mutex); what waits already stays
  // for drain_one().
  virtual void listen() = 0;
  // Takes and handles at most one sample, listening or not.
  virtual bool drain_one() = 0;
};
class OutputBase {
 public:
  virtual ~OutputBase() = default;
  virtual bool wait_for_acknowledgments(std::chrono::milliseconds timeout) const = 0;
  // Writers with MANUAL_BY_TOPIC liveliness: spin() asserts it four times a
  // lease, so that a service with nothing to write stays alive to readers
  // (and a dead one is seen as dead within the lease: ownership moves on).
  virtual std::optional<std::chrono::nanoseconds> manual_liveliness_lease() const = 0;
  virtual void assert_liveliness() = 0;
};
}  // namespace detail

class Service {
 public:
  // `name`: "kinematics": the program is "vdr-<name>" (the log prefix and
  // participant name) and --source-id defaults to it; `description`: the
  // first line of --help.
  Service(const std::string& name, std::string description);
  ~Service();
  Service(const Service&) = delete;
  Service& operator=(const Service&) = delete;

  // The service's own options; add them before parse().
  CLI::App& cli() { return app_; }
  // Parses the command line (the service's options and the shared DDS ones).
  // >= 0: the exit code to return at once (0 after --help, 2 for a bad
  // option, with the message printed); -1: go on.
  int parse(int argc, char** argv);
  // Installs the shutdown handlers and runs `body` (load, declare, spin());
  // an exception from it — or from a listener, carried to this thread — is
  // logged as "error: ..." and gives exit code 1. Else 0.
  int run(const std::function<void()>& body);

  const std::string& program() const { return program_; }
  const DdsOptions& dds_options() const { return dds_options_; }
  // The class of the stream topics (--qos stream | lockstep).
  dds::QosClass stream_class() const { return dds_options_.stream_class(); }
  // The class of `topic` from the one topic list (vdr/topics/topics.hpp):
  // its writers' class, the stream topics following --qos. Throws
  // std::invalid_argument for a topic the list lacks.
  dds::QosClass qos_of(const std::string& topic) const;
  // True when the main inputs are handled on the middleware's receive thread
  // (--dispatch; docs/architecture.md, "Dispatch"). Decided at the first
  // Input; throws std::invalid_argument for --dispatch inline where a handler
  // may block (--qos lockstep, or handlers_may_block()).
  bool inline_dispatch();
  // The service's handlers wait for other samples (collision's feedback
  // wait): under --dispatch auto they run on the service's own thread, as a
  // wait on the receive thread would hold back the very sample it waits for.
  // Call before the first Input.
  void handlers_may_block(std::string why);
  // The instance key of the samples this service writes (--source-id).
  const std::string& source_id() const { return dds_options_.source_id; }
  // The participant, created on first use (after parse()).
  dds::Participant& participant();

  // "[program] message" on stderr.
  void log(const std::string& message) const;
  // A status line every `period_s` seconds while spinning (0: none).
  void report_every(double period_s, std::function<std::string()> line);
  // The "summary: ..." line, logged at the end of spin() and finish().
  void summary(std::function<std::string()> line);
  // `task` on the service's thread at least every `period` while spinning,
  // between samples (a check that must happen also when no input arrives).
  void every(std::chrono::nanoseconds period, std::function<void()> task);

  // The main loop of a data-driven service: handles the inputs' samples on
  // this thread, as they arrive, until shutdown is requested, then finish().
  // Rethrows a listener's exception.
  void spin();
  // For a service whose loop is its own (the glove's clock): true once it
  // should stop. Rethrows a listener's exception.
  bool stopping();
  // The end: handles what already arrived (within the exit budget: a writer
  // blocked by a reader that never acknowledges must not hold the exit),
  // waits for every output's acknowledgements — against the exit budget, or
  // for at most `ack_wait` when given (the glove's --linger after a natural
  // end) — and logs the summary. spin() calls it; later calls do nothing.
  void finish(std::optional<std::chrono::milliseconds> ack_wait = std::nullopt);

  // Internal, for Input. The dispatch lock: a listening input takes and
  // handles each sample under it, and the service's own thread holds it around
  // its periodic tasks, reports and drains, so a handler on the middleware's
  // thread never runs beside them and samples are handled in order. The
  // middleware's thread only tries it: what it cannot take then, this
  // service's thread takes right after (dispatch_busy(), drain_listened()).
  std::mutex& dispatch_mutex() { return dispatch_mutex_; }
  // Under the dispatch lock: runs `handle` unless the service finished or a
  // handler failed; an exception it throws stops the service (fail()).
  template <class F>
  void handle_listened(const std::string& topic, F&& handle) {
    if (closed_) return;
    try {
      handle();
    } catch (...) {
      closed_ = true;
      fail(topic, std::current_exception());
    }
  }
  // Internal, for Input: a listening input's samples wait for this service's
  // thread, which held the dispatch lock when they came (see drain_listened).
  void dispatch_busy();
  // Internal, for Input, Listener and Output.
  void add_input(detail::InputBase* input, dds::detail::ReaderBase& reader);
  void remove_input(detail::InputBase* input, dds::detail::ReaderBase& reader);
  void add_output(detail::OutputBase* output);
  void remove_output(detail::OutputBase* output);
  // A listener failed: spin() or stopping() rethrows `error` on the main
  // thread, naming `topic`. Thread-safe; the first failure wins.
  void fail(const std::string& topic, std::exception_ptr error);

 private:
  // The shortest MANUAL_BY_TOPIC lease of the outputs; nullopt when none has one.
  std::optional<std::chrono::nanoseconds> shortest_manual_lease() const;
  void rethrow_failure();
  // One sample of each input that has one; false when none had.
  bool handle_each_once();
  // Takes and handles, under the dispatch lock, what listening inputs left
  // since the last call (at most kMaxPasses per input); true when more is left.
  bool drain_listened();

  std::string program_;
  CLI::App app_;
  DdsOptions dds_options_;
  std::unique_ptr<dds::Participant> participant_;
  std::unique_ptr<dds::WaitSet> waitset_;
  std::vector<detail::InputBase*> inputs_;
  std::vector<detail::OutputBase*> outputs_;
  double report_period_s_{0};
  std::function<std::string()> report_;
  struct Periodic {
    std::chrono::steady_clock::duration period;
    std::function<void()> task;
    std::chrono::steady_clock::time_point next;
  };
  std::vector<Periodic> periodic_;
  std::function<std::string()> summary_;
  bool finished_{false};
  std::optional<bool> inline_dispatch_;
  std::string blocking_handlers_;              // why handlers may block; empty: they never do
  std::mutex dispatch_mutex_;                  // see dispatch_mutex()
  bool closed_{false};                         // guarded by dispatch_mutex_
  std::atomic<bool> dispatch_pending_{false};  // set by dispatch_busy()
  std::mutex failure_mutex_;                   // guards the two members below
  std::exception_ptr failure_;
  std::string failure_topic_;
};

// An output: a writer of `topic`, whose samples are waited for at the end.
template <class T>
class Output final : public detail::OutputBase {
 public:
  Output(Service& service, const std::string& topic, dds::QosClass qos,
         const dds::WriterOptions& options = {})
      : service_(service), writer_(service.participant(), topic, qos, options) {
    service_.add_output(this);
  }
  // In the topic's own class (Service::qos_of).
  Output(Service& service, const std::string& topic, const dds::WriterOptions& options = {})
      : Output(service, topic, service.qos_of(topic), options) {}
  ~Output() override { service_.remove_output(this); }
  Output(const Output&) = delete;
  Output& operator=(const Output&) = delete;

  // False when the middleware refused the sample (counted in stats()).
  bool write(const T& sample) { return writer_.write(sample); }
  dds::WriterStats stats() const { return writer_.stats(); }
  dds::Writer<T>& writer() { return writer_; }
  bool wait_for_acknowledgments(std::chrono::milliseconds timeout) const override {
    return writer_.wait_for_acknowledgments(timeout);
  }
  std::optional<std::chrono::nanoseconds> manual_liveliness_lease() const override {
    return writer_.manual_liveliness_lease();
  }
  void assert_liveliness() override { writer_.assert_liveliness(); }

 private:
  Service& service_;
  dds::Writer<T> writer_;
};

// A main input: every sample of `topic` is taken on the service's thread
// (spin(), finish()) into one reused T and handed to `handle`, in arrival order.
template <class T>
class Input final : public detail::InputBase {
 public:
  using Handler = std::function<void(const T& sample)>;
  // With the sample's info (its writer, its stamps).
  using InfoHandler = std::function<void(const T& sample, const dds::SampleInfo& info)>;
  Input(Service& service, const std::string& topic, dds::QosClass qos, InfoHandler handle)
      : service_(service), handle_(std::move(handle)), reader_(service.participant(), topic, qos) {
    service_.add_input(this, reader_.erased());
  }
  Input(Service& service, const std::string& topic, dds::QosClass qos, Handler handle)
      : Input(service, topic, qos,
              InfoHandler([h = std::move(handle)](const T& s, const dds::SampleInfo&) { h(s); })) {}
  // In the topic's own class (Service::qos_of).
  Input(Service& service, const std::string& topic, Handler handle)
      : Input(service, topic, service.qos_of(topic), std::move(handle)) {}
  Input(Service& service, const std::string& topic, InfoHandler handle)
      : Input(service, topic, service.qos_of(topic), std::move(handle)) {}
  ~Input() override { service_.remove_input(this, reader_.erased()); }
  Input(const Input&) = delete;
  Input& operator=(const Input&) = delete;

  bool handle_one() override { return !listening_ && drain_one(); }
  bool drain_one() override {
    if (!reader_.take(sample_, &info_, std::chrono::nanoseconds::zero())) return false;
    handle_(sample_, info_);
    return true;
  }
  void listen() override {
    listening_ = true;
    reader_.listen(
        [this](const T& sample, const dds::SampleInfo& info) {
          service_.handle_listened(reader_.topic(), [&] { handle_(sample, info); });
        },
        &service_.dispatch_mutex(), [this] { service_.dispatch_busy(); });
  }
  dds::ReaderStats stats() const { return reader_.stats(); }
  dds::Reader<T>& reader() { return reader_; }

 private:
  Service& service_;
  // Before the reader: a listening reader's callback uses it until the reader is gone.
  InfoHandler handle_;
  dds::Reader<T> reader_;
  T sample_;
  dds::SampleInfo info_;
  bool listening_{false};
};

// A side input: `handle` runs on the middleware's thread for every sample
// (state that the main input's handler reads, under the caller's lock). An
// exception it throws stops the service with a message on the main thread.
template <class T>
class Listener {
 public:
  using Handler = std::function<void(const T& sample, const dds::SampleInfo& info)>;
  Listener(Service& service, const std::string& topic, dds::QosClass qos, Handler handle)
      : reader_(
            service.participant(), topic, qos,
            [&service, topic, handle = std::move(handle)](const T& s, const dds::SampleInfo& info) {
              try {
                handle(s, info);
              } catch (...) {
                service.fail(topic, std::current_exception());
              }
            }) {}
  // In the topic's own class (Service::qos_of).
  Listener(Service& service, const std::string& topic, Handler handle)
      : Listener(service, topic, service.qos_of(topic), std::move(handle)) {}
  dds::ReaderStats stats() const { return reader_.stats(); }
  dds::Reader<T>& reader() { return reader_; }

 private:
  dds::Reader<T> reader_;
};

}  // namespace vdr::service
