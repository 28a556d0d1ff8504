# The algorithm registry (algorithms.cpp names every algorithm and chooses the
# engine's code or the lesson's), the progressive BDPT with its per-strategy images,
# and the rules every command's flags share (flag_rules.h, cli_errors.h: CLI11). The
# tests, the commands (src/cli/, src/convergence/) and the viewer build on it.
add_library(edubpt_algorithms STATIC algorithms.cpp bdpt_renderer.cpp strategy_images.cpp)
target_include_directories(edubpt_algorithms PUBLIC ${CMAKE_SOURCE_DIR}/src)
target_link_libraries(edubpt_algorithms PUBLIC edubpt_lib CLI11::CLI11)
