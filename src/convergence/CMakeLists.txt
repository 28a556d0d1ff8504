# Chapter "results" (レンダリング結果): convergence reports and the bare ray rate.
target_sources(edubpt_lib PRIVATE convergence.cpp)

# The `edubpt converge` subcommand and its steps need CLI11 and the algorithm registry,
# so they belong to edubpt_app, which src/app/CMakeLists.txt defines after the chapter
# folders. The call is deferred to the end of src/CMakeLists.txt, when it exists.
function(edubpt_add_converge_command)
  set(sources ${CMAKE_SOURCE_DIR}/src/convergence/converge_command.cpp
              ${CMAKE_SOURCE_DIR}/src/convergence/converge_steps.cpp)
  target_sources(edubpt_app PRIVATE ${sources})
  # Where tools/plot_convergence.py and .venv are (the plots step).
  set_source_files_properties(${CMAKE_SOURCE_DIR}/src/convergence/converge_steps.cpp TARGET_DIRECTORY edubpt_app
                              PROPERTIES COMPILE_DEFINITIONS "EDUBPT_SOURCE_DIR=\"${CMAKE_SOURCE_DIR}\"")
endfunction()
cmake_language(DEFER DIRECTORY ${CMAKE_SOURCE_DIR}/src CALL edubpt_add_converge_command)
