# The paper's section 7.1 force validation (docs/validation.md): vdr_validation,
# the library that runs the experiment and reports it (its tests are in
# tests/validation/force), and vdr-validate-force, the program that writes the
# CSV, summary and figures.
add_library(vdr_validation STATIC
  src/force_validation.cpp
  src/report.cpp)
target_include_directories(vdr_validation PUBLIC include)
target_link_libraries(vdr_validation PUBLIC vdr_force vdr_kinematics vdr_model vdr_plot Eigen3::Eigen)

add_executable(validate_force src/validate_force_main.cpp)
set_target_properties(validate_force PROPERTIES OUTPUT_NAME vdr-validate-force)
target_link_libraries(validate_force PRIVATE vdr_validation CLI11::CLI11)
# --package-path (header-only; vdr_service itself would bring DDS along).
target_include_directories(validate_force PRIVATE ${VDR_SOURCE_DIR}/services/service/include)
target_compile_definitions(validate_force PRIVATE VDR_MODELS_DIR="${VDR_MODELS_DIR}")

# The MuJoCo reference for the same experiment (docs/validation.md, "MuJoCo
# reference"): kept apart so vdr_validation stays free of the physics engine.
add_library(vdr_validation_mujoco STATIC src/mujoco_validation.cpp)
target_include_directories(vdr_validation_mujoco PUBLIC include)
target_link_libraries(vdr_validation_mujoco PUBLIC vdr_validation PRIVATE vdr_robot vdr_kinematics)
target_link_libraries(validate_force PRIVATE vdr_validation_mujoco)
