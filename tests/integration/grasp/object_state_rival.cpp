// object-state-rival: a second writer of ObjectState for the ownership test.
// It writes the named object at a pose of its own, at a fixed rate, with the
// ObjectState writer profile of the profiles file it is given (the test gives
// it a copy of the system's profiles with another ownership strength). At the
// end it prints "rival: wrote=<n> matched=<readers>" on stdout.

#include <vdr/dds/dds.hpp>
#include <vdr/topics/topics.hpp>

#include <vdr_idl/grasp.h>

#include <CLI/CLI.hpp>

#include <chrono>
#include <iostream>
#include <thread>

int main(int argc, char** argv) {
  using namespace vdr;
  CLI::App app{"Writes ObjectState samples that compete with the grasp service's.",
               "object-state-rival"};
  int domain = 0;
  std::string profiles;
  std::string object = "cylinder";
  std::string source_id = "rival";
  double x_m = 1.0;
  double rate_hz = 100.0;
  double duration_s = 2.0;
  int wait_readers = 1;
  app.add_option("--domain", domain, "DDS domain")->required();
  app.add_option("--qos-file", profiles, "XML profiles")->required()->check(CLI::ExistingFile);
  app.add_option("--object", object, "Object id (the key)");
  app.add_option("--source-id", source_id, "source_id written in every sample");
  app.add_option("--x", x_m, "x of the object's world position, m");
  app.add_option("--rate", rate_hz, "Samples per second")->check(CLI::PositiveNumber);
  app.add_option("--duration", duration_s, "Seconds of writing")->check(CLI::PositiveNumber);
  app.add_option("--wait-readers", wait_readers, "Readers to wait for before writing (10 s)");
  CLI11_PARSE(app, argc, argv);

  try {
    dds::ParticipantConfig config;
    config.domain_id = domain;
    config.profiles_file = profiles;
    config.name = "object-state-rival";
    dds::Participant participant(config);
    dds::Writer<msg::ObjectState> writer(participant, topics::kObjectState, dds::QosClass::kState);
    if (!writer.wait_for_readers(wait_readers, std::chrono::seconds(10))) {
      std::cerr << "object-state-rival: no " << wait_readers << " reader(s) within 10 s\n";
      return 1;
    }
    msg::ObjectState s;
    s.object_id(object);
    s.source_id(source_id);
    s.parent_frame("world");
    s.T_world_object().position_m().x(x_m);
    s.T_world_object().orientation().w(1.0);
    s.T_parent_object(s.T_world_object());
    const auto period = std::chrono::duration<double>(1.0 / rate_hz);
    const auto start = std::chrono::steady_clock::now();
    const auto samples = static_cast<std::uint64_t>(duration_s * rate_hz);
    for (std::uint64_t i = 1; i <= samples; ++i) {
      s.header().sequence_number(i);
      writer.write(s);
      std::this_thread::sleep_until(start + std::chrono::duration_cast<std::chrono::nanoseconds>(
                                                period * static_cast<double>(i)));
    }
    writer.wait_for_acknowledgments(std::chrono::seconds(2));
    const auto stats = writer.stats();
    std::cout << "rival: wrote=" << stats.written << " matched=" << stats.matched_readers
              << std::endl;
  } catch (const std::exception& e) {
    std::cerr << "object-state-rival: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
