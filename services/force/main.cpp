// vdr-force: the process. The service itself is vdr::force_service::run
// (service.cpp), so that vdr-compose can host it too.

#include <vdr/service/components.hpp>

int main(int argc, char** argv) { return vdr::force_service::run(argc, argv); }
