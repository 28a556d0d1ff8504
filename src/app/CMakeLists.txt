# The algorithm registry (algorithms.cpp names every algorithm), which the tests and the
# viewer use; the command line's subcommands render, bench, converge and inspect (with
# CLI11), and the command line itself, build/edubpt. A test program links only the
# registry unless it tests a subcommand: an edit to a chapter's header then does not
# recompile the subcommands for it.
add_library(edubpt_algorithms STATIC algorithms.cpp bdpt_renderer.cpp strategy_images.cpp)
target_include_directories(edubpt_algorithms PUBLIC ${CMAKE_SOURCE_DIR}/src)
target_link_libraries(edubpt_algorithms PUBLIC edubpt_lib)
add_library(edubpt_app STATIC bench.cpp inspect_command.cpp render_command.cpp)
target_link_libraries(edubpt_app PUBLIC edubpt_algorithms CLI11::CLI11)
add_executable(edubpt main.cpp)
target_link_libraries(edubpt PRIVATE edubpt_app)
