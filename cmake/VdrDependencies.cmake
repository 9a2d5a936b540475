# Every third-party package, found once. All come from Debian 12.
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(fastcdr REQUIRED)
find_package(fastrtps 2.9 REQUIRED)
find_package(urdfdom REQUIRED)
find_package(fcl REQUIRED)
find_package(assimp REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
# Boost.Beast and Boost.Asio (libboost-dev, header-only): the viz service's HTTP + WebSocket.
find_package(Boost 1.74 REQUIRED)
find_package(Threads REQUIRED)
find_package(OpenSSL 3 REQUIRED)                 # libssl-dev: the up-front checks of DDS Security files
find_package(Qhull REQUIRED CONFIG)              # libqhull-dev: the grasp wrench-space hull
find_package(mujoco 2.2 REQUIRED CONFIG)         # libmujoco-dev: the robot side's physics
find_library(VDR_TINYXML_LIBRARY tinyxml REQUIRED)  # libtinyxml-dev (urdfdom's parser): URDF line numbers

find_program(FASTDDSGEN fastddsgen REQUIRED)

# urdfdom exports plain variables, not targets: wrap them once.
if(NOT TARGET vdr_urdfdom)
  add_library(vdr_urdfdom INTERFACE)
  target_include_directories(vdr_urdfdom SYSTEM INTERFACE ${urdfdom_INCLUDE_DIRS})
  target_link_libraries(vdr_urdfdom INTERFACE ${urdfdom_LIBRARIES})
endif()

if(VDR_BUILD_TESTS)
  find_package(GTest REQUIRED)
  find_package(orocos_kdl REQUIRED)
  # kdl_parser's CMake config drags in ROS 2's ament; the library and header
  # are all the tests need.
  find_library(KDL_PARSER_LIBRARY kdl_parser REQUIRED)
  find_path(KDL_PARSER_INCLUDE_DIR kdl_parser/kdl_parser.hpp REQUIRED)
  add_library(vdr_kdl INTERFACE)
  target_include_directories(vdr_kdl SYSTEM INTERFACE ${KDL_PARSER_INCLUDE_DIR} ${orocos_kdl_INCLUDE_DIRS})
  target_link_libraries(vdr_kdl INTERFACE ${KDL_PARSER_LIBRARY} ${orocos_kdl_LIBRARIES} vdr_urdfdom)
endif()
if(VDR_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
endif()

# libzstd-dev: compression of MCAP chunks (common/mcap).
find_package(PkgConfig REQUIRED)
pkg_check_modules(ZSTD REQUIRED IMPORTED_TARGET libzstd)
