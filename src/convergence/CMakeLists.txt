# Chapter "results" (レンダリング結果): convergence reports and the bare ray rate
# (convergence.cpp, in the library), and the `edubpt converge` command and its steps.
target_sources(edubpt_lib PRIVATE convergence.cpp)
add_library(edubpt_converge STATIC converge_command.cpp converge_steps.cpp)
target_link_libraries(edubpt_converge PUBLIC edubpt_algorithms)
# Where tools/plot_convergence.py and .venv are (the plots step).
set_source_files_properties(converge_steps.cpp PROPERTIES COMPILE_DEFINITIONS "EDUBPT_SOURCE_DIR=\"${CMAKE_SOURCE_DIR}\"")
