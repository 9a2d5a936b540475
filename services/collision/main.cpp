// vdr-collision: the process. The service itself is vdr::collision_service::run
// (service.cpp), so that vdr-compose can host it too.

#include <vdr/service/components.hpp>

int main(int argc, char** argv) { return vdr::collision_service::run(argc, argv); }
