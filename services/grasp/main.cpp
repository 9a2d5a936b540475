// vdr-grasp: the process. The service itself is vdr::grasp_service::run
// (service.cpp), so that vdr-compose can host it too.

#include <vdr/service/components.hpp>

int main(int argc, char** argv) { return vdr::grasp_service::run(argc, argv); }
