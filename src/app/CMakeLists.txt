# The command line, build/edubpt. algorithms.cpp names every algorithm.
add_library(edubpt_app STATIC algorithms.cpp bench.cpp inspect_command.cpp)
target_include_directories(edubpt_app PUBLIC ${CMAKE_SOURCE_DIR}/src)
target_link_libraries(edubpt_app PUBLIC edubpt_lib CLI11::CLI11)
add_executable(edubpt main.cpp)
target_link_libraries(edubpt PRIVATE edubpt_app)
