# The progressive viewer (chapter 08, "reading the strategy grid"): one library
# with the whole interface, which calls OpenGL but links no GL library, and two
# programs that pick their GL: a window (GLFW + libGL) and an off-screen twin
# (OSMesa only; linking libGL as well gives black images).
pkg_check_modules(IMGUI REQUIRED IMPORTED_TARGET imgui)
pkg_check_modules(GLFW REQUIRED IMPORTED_TARGET glfw3)
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
find_package(OpenGL REQUIRED COMPONENTS OpenGL)

set(IMGUI_BACKENDS /usr/share/doc/libimgui-dev/examples/backends)

# The render session and its backends draw nothing: tests/test_viewer.cpp drives them too.
add_library(edubpt_viewer_session STATIC session.cpp backend.cpp bdpt_backend.cpp)
target_include_directories(edubpt_viewer_session PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(edubpt_viewer_session PUBLIC edubpt_algorithms)

# The display mapping and the layout draw nothing either: tested in-process too.
add_library(edubpt_viewer_display STATIC display.cpp layout.cpp)
target_include_directories(edubpt_viewer_display PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(edubpt_viewer_display PUBLIC edubpt_lib)

# The interface: the glue (ui.cpp), one file per window, the plot, the textures.
add_library(edubpt_viewer_ui STATIC ui.cpp controls_panel.cpp image_panel.cpp grid_panel.cpp pixel_panel.cpp
            error_panel.cpp inspect_panel.cpp plot.cpp gl_images.cpp options.cpp app.cpp
            ${IMGUI_BACKENDS}/imgui_impl_opengl2.cpp)
target_include_directories(edubpt_viewer_ui PUBLIC ${CMAKE_SOURCE_DIR} /usr/include/imgui/backends)
target_link_libraries(edubpt_viewer_ui PUBLIC edubpt_viewer_session edubpt_viewer_display PkgConfig::IMGUI CLI11::CLI11
                      PRIVATE PkgConfig::STB)
# The ImGui backends are third-party code: no warnings of ours for them.
set_source_files_properties(${IMGUI_BACKENDS}/imgui_impl_opengl2.cpp ${IMGUI_BACKENDS}/imgui_impl_glfw.cpp
                            PROPERTIES COMPILE_OPTIONS "-w")

add_executable(edubpt-viewer main_window.cpp ${IMGUI_BACKENDS}/imgui_impl_glfw.cpp)
target_link_libraries(edubpt-viewer PRIVATE edubpt_viewer_ui PkgConfig::GLFW OpenGL::GL)

add_executable(edubpt-viewer-headless main_headless.cpp)
target_link_libraries(edubpt-viewer-headless PRIVATE edubpt_viewer_ui PkgConfig::OSMESA)

# The window program starts, renders and quits under a virtual display.
find_program(XVFB_RUN xvfb-run)
if(XVFB_RUN)
  add_test(NAME "viewer: the window program renders under xvfb-run"
           COMMAND ${XVFB_RUN} -a -s "-screen 0 1280x800x24"
                   $<TARGET_FILE:edubpt-viewer> ${CMAKE_SOURCE_DIR}/scenes/cornell.toml
                   --algo pt --spp 2 --frames 10 --width 1024 --height 640 --expect-rendered
                   --screenshot ${CMAKE_BINARY_DIR}/viewer-window-test.png)
else()
  add_test(NAME "viewer: the window program renders under xvfb-run"
           COMMAND ${CMAKE_COMMAND} -E echo "SKIPPED: xvfb-run is not installed (apt-get install xvfb)")
  set_tests_properties("viewer: the window program renders under xvfb-run" PROPERTIES SKIP_REGULAR_EXPRESSION "SKIPPED")
endif()
set_tests_properties("viewer: the window program renders under xvfb-run" PROPERTIES LABELS slow TIMEOUT 120)

# tests/test_viewer.cpp runs the headless program, and the session in-process.
if(TARGET test_viewer)
  add_dependencies(test_viewer edubpt-viewer-headless)
  target_link_libraries(test_viewer PRIVATE edubpt_viewer_session edubpt_viewer_display)
  target_compile_definitions(test_viewer PRIVATE EDUBPT_VIEWER_SESSION)
endif()
# tests/test_inspect.cpp clicks a pixel in the headless viewer's inspect mode.
if(TARGET test_inspect)
  add_dependencies(test_inspect edubpt-viewer-headless)
endif()
# tests/test_faults.cpp gives the headless viewer bad input.
if(TARGET test_faults)
  add_dependencies(test_faults edubpt-viewer-headless)
endif()
