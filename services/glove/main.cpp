// vdr-glove: the process. The service itself is vdr::glove_service::run
// (service.cpp), so that vdr-compose can host it too.

#include <vdr/service/components.hpp>

int main(int argc, char** argv) { return vdr::glove_service::run(argc, argv); }
