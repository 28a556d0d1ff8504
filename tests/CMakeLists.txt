# One doctest program per file tests/test_NAME.cpp, with CTest label NAME
# (`ctest -L camera`). Shared tools (the chi-square harness, z-tests) are in support/;
# so are the one way to run a program (support/process.h), the one way to make a test
# scene (support/test_scenes.h) and the check of what a test needs beyond the build
# (support/needs.py, which names the command that installs what is missing).
add_library(edubpt_test_support STATIC support/doctest_main.cpp support/process.cpp support/test_scenes.cpp)
target_include_directories(edubpt_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(edubpt_test_support PUBLIC edubpt_algorithms doctest::doctest)
target_compile_definitions(edubpt_test_support PUBLIC
  EDUBPT_SOURCE_DIR="${CMAKE_SOURCE_DIR}" EDUBPT_BINARY_DIR="${CMAKE_BINARY_DIR}")

# Each test case is registered after its program links (tests/cmake/discover_tests.py),
# labelled by cost: `quick` and its chapter's label, or `slow` for the long statistical
# runs (a test case in the doctest suite "slow"). `ctest -L quick`: every chapter's quick
# claims; `ctest -L camera`: chapter camera's; `ctest -R "^camera: "`: all of camera's.
find_package(Python3 REQUIRED COMPONENTS Interpreter)
function(edubpt_register_tests target label)
  set(tests_file ${CMAKE_CURRENT_BINARY_DIR}/${target}_tests.cmake)
  add_custom_command(TARGET ${target} POST_BUILD BYPRODUCTS ${tests_file}
    COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/cmake/discover_tests.py
            $<TARGET_FILE:${target}> ${label} ${CMAKE_SOURCE_DIR} ${tests_file}
    VERBATIM)
  set(include_file ${CMAKE_CURRENT_BINARY_DIR}/${target}_include.cmake)
  file(WRITE ${include_file}
    "if(EXISTS \"${tests_file}\")\n  include(\"${tests_file}\")\nelse()\n"
    "  add_test(${target}_NOT_BUILT ${target}_NOT_BUILT)\nendif()\n")
  set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES ${include_file})
endfunction()

file(GLOB test_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
foreach(source ${test_sources})
  get_filename_component(stem ${source} NAME_WE)
  string(REGEX REPLACE "^test_" "" label ${stem})
  string(REGEX REPLACE "^stability_.*" "stability" label ${label})  # test_stability_*.cpp: label stability
  add_executable(${stem} ${source})
  target_link_libraries(${stem} PRIVATE edubpt_test_support)
  # OMP_WAIT_POLICY=PASSIVE (set by discover_tests.py): threads that wait at the end of
  # a pass sleep instead of spinning, so that two test processes sharing the cores
  # (`ctest -j2`) do not take each other's core at every one of a test's small passes.
  edubpt_register_tests(${stem} ${label})
endforeach()

# What each test program needs beyond the registry, declared: the programs that run
# build/edubpt (or a chapter program, built with it) need it built first; the others
# relink alone, so that a chapter's test rebuilds quickly after an edit. A program
# that tests converge's steps in-process links them.
foreach(stem test_book test_cli test_convergence test_engine_figures test_faults test_fuzz test_inspect
             test_stability_fuzz test_viewer)
  add_dependencies(${stem} edubpt)
endforeach()
target_link_libraries(test_convergence PRIVATE edubpt_converge)

# A test that needs tools beyond the build runs through support/needs.py, which checks
# them first: for each one missing, the test fails with the command that installs it.
set(needs ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/support/needs.py)

# The book: every code excerpt in chapters/ matches the source it quotes.
add_test(NAME "book: code excerpts match src/" COMMAND ${needs} venv module:cogapp -- ${CMAKE_SOURCE_DIR}/tools/excerpts check)
set_tests_properties("book: code excerpts match src/" PROPERTIES LABELS "book;quick")
# The book: every link between chapters, code, tests and slides resolves.
add_test(NAME "book: links resolve" COMMAND python3 ${CMAKE_SOURCE_DIR}/tools/check_links.py)
set_tests_properties("book: links resolve" PROPERTIES LABELS "book;quick")
# The slides build into one offline HTML file (no external resource).
add_test(NAME "book: slides build offline"
         COMMAND ${needs} pandoc -- sh -c "tools/make-slides && ! grep -Eq '(src|href)=\"https?:' build/slides/lecture.html")
set_tests_properties("book: slides build offline" PROPERTIES LABELS slow WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
# The exercises (tools/exercise): the chapters' Exercises sections are made from
# tools/exercises.toml, and every exercise grades as it should: its stub and each of
# its two wrong answers, built beside this build, fail their claims; the original
# passes them.
add_test(NAME "exercises: the chapters' Exercises sections match tools/exercises.toml"
         COMMAND python3 ${CMAKE_SOURCE_DIR}/tools/exercise.py book check)
set_tests_properties("exercises: the chapters' Exercises sections match tools/exercises.toml"
                     PROPERTIES LABELS "exercises;quick")
add_test(NAME "exercises: every stub and wrong answer fails its claims, every original passes them"
         COMMAND python3 ${CMAKE_SOURCE_DIR}/tools/exercise.py selftest --build ${CMAKE_BINARY_DIR})
set_tests_properties("exercises: every stub and wrong answer fails its claims, every original passes them"
                     PROPERTIES LABELS slow ENVIRONMENT OMP_WAIT_POLICY=PASSIVE)
add_test(NAME "exercises: start and reset never lose the student's other work"
         COMMAND python3 ${CMAKE_SOURCE_DIR}/tests/exercise_workflow.py)
set_tests_properties("exercises: start and reset never lose the student's other work"
                     PROPERTIES LABELS "exercises;quick")
# The slides in headless Chromium: every slide renders inside its box, images load, no TeX
# is left as text, the keys and the presenter window work, one printed page per slide;
# a deck with deliberate faults fails. Screenshots: build/slides/screenshots/.
add_test(NAME "slides: the deck checked in a browser"
         COMMAND python3 ${CMAKE_SOURCE_DIR}/tests/slides/test_slides.py)
set_tests_properties("slides: the deck checked in a browser" PROPERTIES
                     LABELS "slides;slow" TIMEOUT 900 WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
# The code's shape (tools/check-code-shape): no function in src/ or viewer/ over 80
# lines but the engine kernels it names, and no JSON written by hand; and the
# checker itself fails on each of those faults.
add_test(NAME "code shape: no function over 80 lines but the engine kernels, no JSON written by hand"
         COMMAND ${needs} ctags -- python3 ${CMAKE_SOURCE_DIR}/tools/check_code_shape.py)
set_tests_properties("code shape: no function over 80 lines but the engine kernels, no JSON written by hand"
                     PROPERTIES LABELS "code_shape;quick")
add_test(NAME "code shape: the checker finds a long function and JSON written by hand"
         COMMAND ${needs} ctags -- python3 ${CMAKE_SOURCE_DIR}/tests/code_shape_check.py)
set_tests_properties("code shape: the checker finds a long function and JSON written by hand"
                     PROPERTIES LABELS "code_shape;quick")
# The layers (tools/check_layers.py): includes run one way only, core <- the lesson <-
# the engine <- the registry <- the commands <- the viewer, never into tests/; and the
# checker itself fails on each kind of include against that order.
add_test(NAME "layers: includes run one way only" COMMAND python3 ${CMAKE_SOURCE_DIR}/tools/check_layers.py)
add_test(NAME "layers: the checker finds each include against the order"
         COMMAND python3 ${CMAKE_SOURCE_DIR}/tests/layers_check.py)
set_tests_properties("layers: includes run one way only" "layers: the checker finds each include against the order"
                     PROPERTIES LABELS "layers;quick")
# The draw order (tools/check_draw_order.py): no call takes two random draws as its
# arguments, whose order C++ leaves to the compiler; and the checker fails on each kind.
add_test(NAME "draw order: no call takes two draws as arguments"
         COMMAND python3 ${CMAKE_SOURCE_DIR}/tools/check_draw_order.py ${CMAKE_SOURCE_DIR})
add_test(NAME "draw order: the checker finds each kind of unordered draw"
         COMMAND python3 ${CMAKE_SOURCE_DIR}/tests/draw_order_check.py)
set_tests_properties("draw order: no call takes two draws as arguments"
                     "draw order: the checker finds each kind of unordered draw" PROPERTIES LABELS "layers;quick")
