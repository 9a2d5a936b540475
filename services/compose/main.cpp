// vdr-compose: several pipeline services in one process, as ROS 2 component
// containers host nodes. Each service runs its own run() in its own thread,
// with its own command line and its own participant, exactly as its process
// would; Fast DDS delivers between participants of one process intraprocess
// (no serialization, no socket), while tools outside still see the same topics
// and endpoints. Libraries and services are unchanged.
//
//   vdr-compose kinematics --model hand.urdf --qos lockstep + collision --scene s.yaml ...
//
// The process ends when every service has returned. SIGINT/SIGTERM stop all
// of them; a service that fails (exit code other than 0) stops the others, and
// the process exits with the first failure's code.

#include <vdr/dds/shutdown.hpp>
#include <vdr/service/common.hpp>
#include <vdr/service/components.hpp>

#include <array>
#include <cstring>
#include <iostream>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

namespace {
constexpr const char* kProgram = "vdr-compose";

struct Component {
  const char* name;
  int (*run)(int, char**);
};
constexpr std::array<Component, 5> kComponents{{
    {"glove", &vdr::glove_service::run},
    {"kinematics", &vdr::kinematics_service::run},
    {"collision", &vdr::collision_service::run},
    {"force", &vdr::force_service::run},
    {"grasp", &vdr::grasp_service::run},
}};

void usage(std::ostream& out) {
  out << "usage: vdr-compose SERVICE [ARGS...] [+ SERVICE [ARGS...]]...\n\n"
         "Runs several pipeline services in one process, one thread each, each with its own\n"
         "command line (what follows its name up to the next lone '+') and its own DDS\n"
         "participant; Fast DDS delivers between them intraprocess. SERVICE is one of:";
  for (const auto& c : kComponents) out << " " << c.name;
  out << ".\n`vdr-compose SERVICE --help` prints that service's options.\n\n"
         "Stops on SIGINT/SIGTERM (all services) or when every service has returned; a\n"
         "service that fails stops the others and its exit code is the process's.\n";
}

struct Instance {
  const Component* component{nullptr};
  std::vector<std::string> args;  // argv[0] = "vdr-<name>"
};
}  // namespace

int main(int argc, char** argv) {
  using namespace vdr;
  if (argc < 2 || std::strcmp(argv[1], "--help") == 0 || std::strcmp(argv[1], "-h") == 0) {
    usage(argc < 2 ? std::cerr : std::cout);
    return argc < 2 ? 2 : 0;
  }
  service::prefer_thread_dispatch();
  std::vector<Instance> instances;
  for (int i = 1; i < argc; ++i) {
    const std::string word = argv[i];
    if (instances.empty() || word == "+") {
      if (word == "+") {
        if (++i >= argc) {
          service::log(kProgram, "error: '+' at the end: a service name must follow it");
          return 2;
        }
      }
      const std::string name = argv[i];
      const Component* found = nullptr;
      for (const auto& c : kComponents) {
        if (name == c.name) found = &c;
      }
      if (found == nullptr) {
        std::string known;
        for (const auto& c : kComponents) known += std::string(known.empty() ? "" : ", ") + c.name;
        service::log(kProgram, "error: unknown service '" + name + "' (known: " + known + ")");
        return 2;
      }
      instances.push_back({found, {std::string("vdr-") + found->name}});
      continue;
    }
    instances.back().args.push_back(word);
  }

  // Before any thread exists, so that every thread inherits the handlers' mask.
  dds::install_shutdown_handlers();
  std::mutex mutex;
  int first_failure = 0;
  std::vector<std::thread> threads;
  for (auto& instance : instances) {
    threads.emplace_back([&instance, &mutex, &first_failure] {
      std::vector<char*> argv_c;
      for (auto& a : instance.args) argv_c.push_back(a.data());
      argv_c.push_back(nullptr);
      int code = 1;
      try {
        code = instance.component->run(static_cast<int>(instance.args.size()), argv_c.data());
      } catch (const std::exception& e) {
        service::log(instance.args[0], std::string("error: ") + e.what());
      }
      if (code != 0) {
        std::lock_guard<std::mutex> lock(mutex);
        if (first_failure == 0) {
          first_failure = code;
          service::log(kProgram, instance.args[0] + " exited with status " + std::to_string(code) +
                                     ": stopping the others");
        }
        dds::request_shutdown();
      }
    });
  }
  for (auto& t : threads) t.join();
  return first_failure;
}
