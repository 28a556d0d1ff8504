# The renderer as one library, built from shared infrastructure (core/) and one
# folder per lecture chapter. Each chapter folder adds its own sources and its
# demonstration program (build/chapters/NAME) in its CMakeLists.txt.
add_library(edubpt_lib STATIC)
set_target_properties(edubpt_lib PROPERTIES OUTPUT_NAME edubpt)
target_include_directories(edubpt_lib PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(edubpt_lib PUBLIC OpenMP::OpenMP_CXX PkgConfig::TOMLPP glm::glm nlohmann_json::nlohmann_json PRIVATE PkgConfig::STB tinyexr::tinyexr)

# A chapter's demonstration program: build/chapters/NAME from NAME's demo.cpp.
function(edubpt_chapter_program name source)
  add_executable(chapter_${name} ${source})
  target_link_libraries(chapter_${name} PRIVATE edubpt_lib)
  set_target_properties(chapter_${name} PROPERTIES OUTPUT_NAME ${name}
                        RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/chapters)
endfunction()

set(EDUBPT_CHAPTERS core probability camera path_tracing russian_roulette mis light_tracing bdpt engine)
foreach(dir ${EDUBPT_CHAPTERS})
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()

# The layers above the library, each on the ones before it (tools/check_layers.py):
# the algorithm registry, then the commands.
add_subdirectory(app)
add_subdirectory(convergence)
add_subdirectory(cli)
