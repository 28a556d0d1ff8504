# The command line build/edubpt: its subcommands render, bench and inspect (converge
# is src/convergence/'s), each a list of named steps over the algorithm registry.
add_library(edubpt_cli STATIC bench.cpp inspect_command.cpp render_command.cpp)
target_link_libraries(edubpt_cli PUBLIC edubpt_algorithms edubpt_converge)
add_executable(edubpt main.cpp)
target_link_libraries(edubpt PRIVATE edubpt_cli)
