#include <vdr/service/service.hpp>

#include <vdr/dds/shutdown.hpp>
#include <vdr/topics/topics.hpp>

#include <algorithm>
#include <stdexcept>

namespace vdr::service {
namespace {
// The longest a spinning service sleeps without a report due: a bound on a
// wake-up the middleware might miss, not a polling period (data and
// shutdown wake it at once).
constexpr std::chrono::seconds kMaxWait{1};
// Passes over the inputs between two looks at the report clock and failures.
constexpr int kMaxPasses = 64;
}  // namespace

Service::Service(const std::string& name, std::string description)
    : program_("vdr-" + name), app_(std::move(description), program_) {
  add_dds_options(app_, dds_options_, name);
}

Service::~Service() = default;

int Service::parse(int argc, char** argv) { return parse_command_line(app_, argc, argv); }

int Service::run(const std::function<void()>& body) {
  dds::install_shutdown_handlers();
  try {
    body();
    rethrow_failure();
  } catch (const std::exception& e) {
    log(std::string("error: ") + e.what());
    return 1;
  }
  return 0;
}

dds::Participant& Service::participant() {
  if (!participant_) {
    participant_ = std::make_unique<dds::Participant>(dds_options_.participant_config(program_));
  }
  return *participant_;
}

dds::QosClass Service::qos_of(const std::string& topic) const {
  const topics::Topic* t = topics::find(topic);
  if (t == nullptr) {
    throw std::invalid_argument("topic '" + topic +
                                "' is not in the topic list (vdr/topics/topics.hpp)");
  }
  return t->qos == topics::QosClass::kStream ? stream_class() : t->qos;
}

void Service::log(const std::string& message) const { service::log(program_, message); }

void Service::report_every(double period_s, std::function<std::string()> line) {
  report_period_s_ = period_s;
  report_ = std::move(line);
}

void Service::summary(std::function<std::string()> line) { summary_ = std::move(line); }

void Service::handlers_may_block(std::string why) { blocking_handlers_ = std::move(why); }

bool Service::inline_dispatch() {
  if (inline_dispatch_) return *inline_dispatch_;
  const std::string& choice = dds_options_.dispatch;
  // A reliable write can wait for acknowledgements, and a blocking handler
  // for samples, that reach this process on the receive thread it would hold.
  std::string blocks;
  if (stream_class() != dds::QosClass::kStream) {
    blocks =
        "--qos " + dds_options_.stream_qos + " (a reliable write may wait for acknowledgements)";
  } else if (!blocking_handlers_.empty()) {
    blocks = blocking_handlers_;
  }
  if (choice == "inline" && !blocks.empty()) {
    throw std::invalid_argument("--dispatch inline: its handlers would block the receive thread: " +
                                blocks + "; use --dispatch thread or auto");
  }
  inline_dispatch_ =
      choice == "inline" || (choice == "auto" && blocks.empty() && !thread_dispatch_preferred());
  return *inline_dispatch_;
}

void Service::add_input(detail::InputBase* input, dds::detail::ReaderBase& reader) {
  if (!waitset_) waitset_ = std::make_unique<dds::WaitSet>();
  // A listening input never wakes the WaitSet: its samples are handled where they arrive.
  if (!inline_dispatch()) waitset_->attach_erased(reader);
  inputs_.push_back(input);
}

void Service::remove_input(detail::InputBase* input, dds::detail::ReaderBase& reader) {
  if (!inline_dispatch()) waitset_->detach_erased(reader);
  inputs_.erase(std::remove(inputs_.begin(), inputs_.end(), input), inputs_.end());
}

void Service::every(std::chrono::nanoseconds period, std::function<void()> task) {
  const auto p = std::max(std::chrono::duration_cast<std::chrono::steady_clock::duration>(period),
                          std::chrono::steady_clock::duration(1));
  periodic_.push_back({p, std::move(task), std::chrono::steady_clock::now() + p});
}

void Service::add_output(detail::OutputBase* output) { outputs_.push_back(output); }

std::optional<std::chrono::nanoseconds> Service::shortest_manual_lease() const {
  std::optional<std::chrono::nanoseconds> shortest;
  for (const auto* output : outputs_) {
    if (const auto lease = output->manual_liveliness_lease()) {
      if (!shortest || *lease < *shortest) shortest = lease;
    }
  }
  return shortest;
}

void Service::remove_output(detail::OutputBase* output) {
  outputs_.erase(std::remove(outputs_.begin(), outputs_.end(), output), outputs_.end());
}

void Service::fail(const std::string& topic, std::exception_ptr error) {
  {
    std::lock_guard<std::mutex> lock(failure_mutex_);
    if (failure_) return;
    failure_ = std::move(error);
    failure_topic_ = topic;
  }
  if (waitset_) waitset_->wake();
}

void Service::rethrow_failure() {
  std::exception_ptr error;
  std::string topic;
  {
    std::lock_guard<std::mutex> lock(failure_mutex_);
    error = failure_;
    topic = failure_topic_;
  }
  if (!error) return;
  try {
    std::rethrow_exception(error);
  } catch (const std::exception& e) {
    throw std::runtime_error("handling a sample of " + topic + ": " + e.what());
  } catch (...) {
    throw std::runtime_error("handling a sample of " + topic + ": unknown exception");
  }
}

bool Service::handle_each_once() {
  bool any = false;
  for (auto* input : inputs_) any = input->handle_one() || any;
  return any;
}

bool Service::stopping() {
  rethrow_failure();
  return dds::shutdown_requested();
}

void Service::spin() {
  if (!waitset_) waitset_ = std::make_unique<dds::WaitSet>();
  const auto period = std::chrono::duration_cast<std::chrono::steady_clock::duration>(
      std::chrono::duration<double>(report_period_s_));
  auto next_report = std::chrono::steady_clock::now() + period;
  auto next_assert = std::chrono::steady_clock::now();
  const bool listening = !inputs_.empty() && inline_dispatch();
  if (listening) {
    // From here on the middleware's thread handles each sample as it arrives;
    // what came before spin() (a service that waited for something first)
    // is taken by the first drain below, in order, under the same lock.
    for (auto* input : inputs_) input->listen();
    dispatch_busy();
  }
  while (!stopping()) {
    // Round robin, one sample per input per pass, until every input is empty
    // or kMaxPasses passes: under a stream that never pauses, the report and
    // a listener's failure are still seen. Listening, only what the
    // middleware's thread left while this thread held the dispatch lock.
    bool more = false;
    if (listening) {
      more = drain_listened();
    } else {
      for (int pass = 0; pass < kMaxPasses && !dds::shutdown_requested(); ++pass) {
        if (!(more = handle_each_once())) break;
      }
    }
    auto timeout = more ? std::chrono::steady_clock::duration::zero()
                        : std::chrono::steady_clock::duration(kMaxWait);
    // Every output with manual liveliness, a quarter of the shortest lease
    // apart (an assertion costs one small message; writes assert it too).
    if (const auto lease = shortest_manual_lease()) {
      const auto now = std::chrono::steady_clock::now();
      if (now >= next_assert) {
        for (auto* output : outputs_) {
          if (output->manual_liveliness_lease()) output->assert_liveliness();
        }
        next_assert =
            now + std::chrono::duration_cast<std::chrono::steady_clock::duration>(*lease / 4);
      }
      timeout = std::min(timeout, next_assert - now);
    }
    for (auto& p : periodic_) {
      const auto now = std::chrono::steady_clock::now();
      if (now >= p.next) {
        {
          std::lock_guard<std::mutex> lock(dispatch_mutex_);
          p.task();
        }
        p.next = now + p.period;
        if (listening) more = drain_listened() || more;
      }
      timeout = std::min(timeout, p.next - now);
    }
    if (report_ && report_period_s_ > 0) {
      const auto now = std::chrono::steady_clock::now();
      if (now >= next_report) {
        std::string line;
        {
          std::lock_guard<std::mutex> lock(dispatch_mutex_);
          line = report_();
        }
        if (listening) more = drain_listened() || more;
        log(line);
        next_report = now + period;
      }
      timeout = std::min(timeout, next_report - now);
    }
    if (more) timeout = std::chrono::steady_clock::duration::zero();
    if (dds::shutdown_requested()) break;
    if (timeout > std::chrono::steady_clock::duration::zero()) waitset_->wait(timeout);
  }
  finish();
}

void Service::dispatch_busy() {
  dispatch_pending_.store(true);
  if (waitset_) waitset_->wake();
}

bool Service::drain_listened() {
  if (!dispatch_pending_.exchange(false)) return false;
  std::lock_guard<std::mutex> lock(dispatch_mutex_);
  bool more = false;
  for (auto* input : inputs_) {
    int taken = 0;
    try {
      while (!closed_ && taken < kMaxPasses && input->drain_one()) ++taken;
    } catch (...) {
      closed_ = true;
      throw;
    }
    more = more || taken == kMaxPasses;
  }
  // A stream that never pauses: the rest on the next pass, after the
  // service's own tasks (the middleware's thread is locked out meanwhile).
  if (more) dispatch_pending_.store(true);
  return more;
}

void Service::finish(std::optional<std::chrono::milliseconds> ack_wait) {
  if (finished_) return;
  finished_ = true;
  while (dds::exit_ack_budget_left().count() > 0 && handle_each_once()) {
  }
  {
    // Listening inputs: what the middleware's thread left is handled here,
    // and nothing after it: as with the drain above, the end is what arrived
    // before it.
    std::lock_guard<std::mutex> lock(dispatch_mutex_);
    try {
      for (auto* input : inputs_) {
        while (inline_dispatch_.value_or(false) && !closed_ &&
               dds::exit_ack_budget_left().count() > 0 && input->drain_one()) {
        }
      }
    } catch (...) {
      closed_ = true;  // nothing more on the middleware's thread either
      throw;
    }
    closed_ = true;
  }
  // A reader that never acknowledges is the exit budget's case, not an error.
  const auto deadline =
      std::chrono::steady_clock::now() + ack_wait.value_or(std::chrono::milliseconds::zero());
  for (const auto* output : outputs_) {
    if (ack_wait) {
      const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
          deadline - std::chrono::steady_clock::now());
      output->wait_for_acknowledgments(std::max(left, std::chrono::milliseconds::zero()));
    } else {
      output->wait_for_acknowledgments(dds::exit_ack_budget_left());
    }
  }
  if (summary_) log("summary: " + summary_());
}

}  // namespace vdr::service
