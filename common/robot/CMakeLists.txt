# The robot hand on the far side of the link: a MuJoCo world built from the
# hand model and the scene (libmujoco-dev), its command gate, its parameter
# file, and the section 7.1 press. Pure library: no DDS.
add_library(vdr_robot STATIC src/command_gate.cpp src/press_sim.cpp src/robot_config.cpp
                             src/robot_sim.cpp)
target_include_directories(vdr_robot PUBLIC include)
target_link_libraries(vdr_robot PUBLIC vdr_model Eigen3::Eigen
                      PRIVATE vdr_collision vdr_yaml mujoco::mujoco)
