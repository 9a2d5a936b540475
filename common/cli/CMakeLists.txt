# Checks of command-line values shared by every program (header only, CLI11).
add_library(vdr_cli INTERFACE)
target_include_directories(vdr_cli INTERFACE include)
target_link_libraries(vdr_cli INTERFACE CLI11::CLI11)
