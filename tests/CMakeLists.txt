# One doctest program per file tests/test_NAME.cpp, with CTest label NAME
# (`ctest -L camera`). Shared tools (the chi-square harness, z-tests) are in support/.
add_library(edubpt_test_support STATIC support/doctest_main.cpp)
target_include_directories(edubpt_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(edubpt_test_support PUBLIC edubpt_app doctest::doctest)
target_compile_definitions(edubpt_test_support PUBLIC
  EDUBPT_SOURCE_DIR="${CMAKE_SOURCE_DIR}" EDUBPT_BINARY_DIR="${CMAKE_BINARY_DIR}")

include(doctest)
file(GLOB test_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
foreach(source ${test_sources})
  get_filename_component(stem ${source} NAME_WE)
  string(REGEX REPLACE "^test_" "" label ${stem})
  string(REGEX REPLACE "^stability_.*" "stability" label ${label})  # test_stability_*.cpp: label stability
  add_executable(${stem} ${source})
  target_link_libraries(${stem} PRIVATE edubpt_test_support)
  add_dependencies(${stem} edubpt)
  # OMP_WAIT_POLICY=PASSIVE: threads that wait at the end of a pass sleep instead of
  # spinning. With `ctest -j2` two test processes share the 2 cores, and spinning threads
  # took the other process's core at every one of a test's thousands of small passes:
  # `ctest -L "camera|bdpt" -j2` took 92 s with spinning, 17 s without.
  doctest_discover_tests(${stem} TEST_PREFIX "${label}: " ADD_LABELS 0
                         PROPERTIES LABELS ${label} ENVIRONMENT OMP_WAIT_POLICY=PASSIVE
                         WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
endforeach()

# The book: every code excerpt in chapters/ matches the source it quotes.
add_test(NAME "book: code excerpts match src/" COMMAND ${CMAKE_SOURCE_DIR}/tools/excerpts check)
set_tests_properties("book: code excerpts match src/" PROPERTIES LABELS book)
# The book: every link between chapters, code, tests and slides resolves.
add_test(NAME "book: links resolve" COMMAND python3 ${CMAKE_SOURCE_DIR}/tools/check_links.py)
set_tests_properties("book: links resolve" PROPERTIES LABELS book)
# The slides build into one offline HTML file (no external resource).
add_test(NAME "book: slides build offline"
         COMMAND sh -c "tools/make-slides && ! grep -Eq '(src|href)=\"https?:' build/slides/lecture.html")
set_tests_properties("book: slides build offline" PROPERTIES LABELS book WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
# The slides in headless Chromium: every slide renders inside its box, images load, no TeX
# is left as text, the keys and the presenter window work, one printed page per slide;
# a deck with deliberate faults fails. Screenshots: build/slides/screenshots/.
add_test(NAME "slides: the deck checked in a browser"
         COMMAND python3 ${CMAKE_SOURCE_DIR}/tests/slides/test_slides.py)
set_tests_properties("slides: the deck checked in a browser" PROPERTIES
                     LABELS "slides;slow" TIMEOUT 900 WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
