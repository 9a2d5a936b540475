// vdr-robot: the process. The service itself is vdr::robot_service::run
// (service.cpp).

#include "robot/conversions.hpp"

int main(int argc, char** argv) { return vdr::robot_service::run(argc, argv); }
