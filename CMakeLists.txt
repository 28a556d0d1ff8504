cmake_minimum_required(VERSION 3.25)
project(edubpt LANGUAGES CXX DESCRIPTION "A small bidirectional path tracer, written as a literate program")

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(EDUBPT_NATIVE "Optimise for this machine's processor (-march=native)" ON)
option(EDUBPT_VIEWER "Build the interactive viewer and its headless twin" ON)
option(EDUBPT_LTO "Link-time optimisation in Release builds" ON)
if(EDUBPT_LTO AND CMAKE_BUILD_TYPE STREQUAL "Release")
  include(CheckIPOSupported)
  check_ipo_supported(RESULT edubpt_ipo_supported)
  set(CMAKE_INTERPROCEDURAL_OPTIMIZATION ${edubpt_ipo_supported})
endif()

add_compile_options(-Wall -Wextra -Wpedantic -Wshadow)
# std::sqrt of a negative number (a ray missing a sphere) gives NaN inline, not a
# call into libm to set errno, which nothing here reads. Results are unchanged.
# Every a * b + c rounds twice, as written, not fused into one FMA: the four-lane
# code (src/engine/lanes.h) then computes the same bits as the scalar code.
# Nothing traps on floating-point exceptions, so the compiler may compute an
# operation before the branch that needs it (results unchanged).
add_compile_options(-fno-math-errno -ffp-contract=off -fno-trapping-math)
# GLM (Vec3 = glm::dvec3, src/core/vec3.h), configured alike in every translation
# unit: Vec3 v; is (0, 0, 0); members x, y, z only (no unions of r, g, b / s, t, p).
# No GLM_FORCE_INTRINSICS: engine/lanes.h mirrors the order of GLM's plain C++ code.
add_compile_definitions(GLM_FORCE_CTOR_INIT GLM_FORCE_XYZW_ONLY)
if(EDUBPT_NATIVE)
  add_compile_options(-march=native)
else()
  # Lanes (src/engine/lanes.h) without AVX: emulated, same results; the warning that
  # their calling convention differs concerns only code built with other flags.
  add_compile_options(-Wno-psabi)
  add_link_options(-Wno-psabi)  # also for the link-time optimiser
endif()

find_package(PkgConfig REQUIRED)
find_package(OpenMP REQUIRED)
find_package(CLI11 CONFIG REQUIRED)
find_package(tinyexr CONFIG REQUIRED)
find_package(doctest CONFIG REQUIRED)
find_package(glm CONFIG REQUIRED)
find_package(nlohmann_json 3 CONFIG REQUIRED)
pkg_check_modules(TOMLPP REQUIRED IMPORTED_TARGET tomlplusplus)
pkg_check_modules(STB REQUIRED IMPORTED_TARGET stb)

# Executables land at the top of the build tree: build/edubpt, build/chapters/...
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})

enable_testing()
add_subdirectory(src)
add_subdirectory(tests)
if(EDUBPT_VIEWER AND EXISTS ${CMAKE_SOURCE_DIR}/viewer/CMakeLists.txt)
  add_subdirectory(viewer)
endif()
