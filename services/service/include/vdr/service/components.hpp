#pragma once
// The pipeline's services as functions: each takes its program's command line
// (argv[0] included) and returns its exit code. A service's process calls one
// (services/<name>/main.cpp); vdr-compose runs several in one process.
// Shutdown is process-wide (vdr/dds/shutdown.hpp): SIGINT/SIGTERM, or
// dds::request_shutdown(), ends every service of the process.

namespace vdr {
namespace glove_service {
int run(int argc, char** argv);
}
namespace kinematics_service {
int run(int argc, char** argv);
}
namespace collision_service {
int run(int argc, char** argv);
}
namespace force_service {
int run(int argc, char** argv);
}
namespace grasp_service {
int run(int argc, char** argv);
}
}  // namespace vdr
