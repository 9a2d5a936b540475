# Standalone SVG line plots for the reports of the force validation and the
# space-link experiment. Pure library, no dependencies.
add_library(vdr_plot STATIC src/plot.cpp)
target_include_directories(vdr_plot PUBLIC include)
