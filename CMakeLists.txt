cmake_minimum_required(VERSION 3.25)
project(safeset VERSION 0.1.0 LANGUAGES CXX)

# Safe sets with safety-preserving controllers for linear sampled-data systems.
# Layers (lower never includes higher; tests/layering_check.py enforces it on every include):
#   core < opt < sets < reach < synthesis < control < mpc (Ch. 4); control < filter (Ch. 5); traffic (Ch. 6)
#   needs only core;
#   formats (spec and result files) above both; jobs (one per command, the method registry) and
#   plot (figures from result files) above formats, beside each other; apps/ (CLI) and python/ on top.

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "" FORCE)
endif()
# Optional: with ccache installed, other worktrees and presets reuse compiled objects (a fresh
# build takes ~15 min on 2 cores). Paths are made relative by CCACHE_BASEDIR if the user sets it.
find_program(SAFESET_CCACHE ccache)
if(SAFESET_CCACHE AND NOT CMAKE_CXX_COMPILER_LAUNCHER)
  set(CMAKE_CXX_COMPILER_LAUNCHER "${SAFESET_CCACHE}")
endif()

option(SAFESET_WERROR "Treat warnings as errors" OFF)
option(SAFESET_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(SAFESET_BUILD_TESTS "Build unit tests" ON)
option(SAFESET_BUILD_BENCH "Build Google Benchmark targets" ON)
option(SAFESET_BUILD_PYTHON "Build the safeset Python module (pybind11, /usr/bin/python3)" ON)

find_package(PkgConfig REQUIRED)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
pkg_check_modules(CLP REQUIRED IMPORTED_TARGET clp)
pkg_check_modules(IPOPT REQUIRED IMPORTED_TARGET ipopt)
pkg_check_modules(YAMLCPP REQUIRED IMPORTED_TARGET yaml-cpp)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(CLI11 CONFIG REQUIRED)
find_package(fmt REQUIRED)
find_package(pugixml REQUIRED)
find_package(Boost 1.74 REQUIRED)  # header-only: Boost.Geometry (traffic), Boost.Odeint (filter)
# CHOLMOD (SuiteSparse, Debian libsuitesparse-dev) has neither a pkg-config file nor a CMake
# config in Debian 12: the opt layer includes <suitesparse/cholmod.h> and links the library by
# its absolute path (so the exported static library needs nothing in safesetConfig.cmake), and
# libgomp (which CHOLMOD links anyway) to keep CHOLMOD's OpenMP regions on one thread.
find_library(CHOLMOD_LIBRARY cholmod REQUIRED)
# The reduced Newton method calls dsyrk/dpotrf/dtrsm of the system BLAS/LAPACK directly (the
# libraries CHOLMOD links anyway; Debian libblas-dev, liblapack-dev), by absolute path as CHOLMOD.
find_library(LAPACK_LIBRARY lapack REQUIRED)
find_library(BLAS_LIBRARY blas REQUIRED)

set(SAFESET_WARNINGS -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor -Wold-style-cast
    -Wcast-align -Woverloaded-virtual -Wnull-dereference)
if(SAFESET_WERROR)
  list(APPEND SAFESET_WARNINGS -Werror)
endif()

if(SAFESET_SANITIZE)
  # UBSan without its alignment, null and pointer-overflow checks: on Eigen-heavy files they
  # doubled the compile time (reach/lqr.cpp at -O1 -g0: 78 s with, 41 s without; CI must stay
  # well under 20 min), while ASan itself reports null dereferences and Eigen asserts its own
  # alignment. Every other UBSan check stays on and aborts the test.
  add_compile_options(-fsanitize=address,undefined -fno-sanitize=alignment,null,pointer-overflow
    -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

# One static library per layer, linked only downwards, so a higher layer cannot be used
# by a lower one (the link would fail). `safeset` bundles them for consumers.
function(safeset_layer name)
  cmake_parse_arguments(L "" "" "DEPS;PRIVATE_DEPS" ${ARGN})
  file(GLOB_RECURSE _src CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/${name}/*.cpp)
  add_library(safeset_${name} STATIC ${_src})
  add_library(safeset::${name} ALIAS safeset_${name})
  target_include_directories(safeset_${name} PUBLIC
    $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  target_link_libraries(safeset_${name} PUBLIC Eigen3::Eigen ${L_DEPS} PRIVATE ${L_PRIVATE_DEPS})
  target_compile_options(safeset_${name} PRIVATE ${SAFESET_WARNINGS})
  set_target_properties(safeset_${name} PROPERTIES POSITION_INDEPENDENT_CODE ON)
endfunction()

include(GNUInstallDirs)
safeset_layer(core)
safeset_layer(opt DEPS safeset_core PRIVATE_DEPS PkgConfig::CLP PkgConfig::IPOPT ${CHOLMOD_LIBRARY} ${LAPACK_LIBRARY}
  ${BLAS_LIBRARY} gomp)
safeset_layer(sets DEPS safeset_opt)
safeset_layer(reach DEPS safeset_sets)
safeset_layer(synthesis DEPS safeset_reach)
safeset_layer(control DEPS safeset_synthesis)
# Chapter 4: observer, estimation-error sets and the offline parts of the output-feedback MPC.
safeset_layer(mpc DEPS safeset_control)
# Chapter 5: set-membership identification and the safety filter.
safeset_layer(filter DEPS safeset_control PRIVATE_DEPS Boost::headers)  # Boost.Odeint: the ODE plants
# Chapter 6 needs only core: occupancy polygons and CommonRoad scenarios are their own world.
safeset_layer(traffic DEPS safeset_core Boost::headers PRIVATE_DEPS pugixml::pugixml)
# yaml-cpp and nlohmann_json are PUBLIC: formats/spec_node.hpp exposes YAML::Node and the result
# headers nlohmann::json.
safeset_layer(formats DEPS safeset_mpc safeset_filter safeset_traffic PkgConfig::YAMLCPP nlohmann_json::nlohmann_json
  PRIVATE_DEPS fmt::fmt)
target_compile_definitions(safeset_formats PRIVATE SAFESET_VERSION="${PROJECT_VERSION}")
safeset_layer(jobs DEPS safeset_formats PRIVATE_DEPS fmt::fmt)
safeset_layer(plot DEPS safeset_formats PRIVATE_DEPS fmt::fmt)

add_library(safeset INTERFACE)
add_library(safeset::safeset ALIAS safeset)
target_link_libraries(safeset INTERFACE safeset_jobs safeset_plot safeset_mpc)

file(GLOB _cli_src CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/apps/*.cpp)
add_executable(safeset_cli ${_cli_src})
set_target_properties(safeset_cli PROPERTIES OUTPUT_NAME safeset)
target_link_libraries(safeset_cli PRIVATE safeset CLI11::CLI11 fmt::fmt nlohmann_json::nlohmann_json)
target_compile_options(safeset_cli PRIVATE ${SAFESET_WARNINGS})

if(SAFESET_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(SAFESET_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(SAFESET_BUILD_PYTHON)
  add_subdirectory(python)
endif()

# Installed package: headers, the layer libraries, the CLI and a CMake config, so that
# find_package(safeset) + target_link_libraries(app safeset::safeset) works (tests/package/).
install(TARGETS safeset safeset_core safeset_opt safeset_sets safeset_reach safeset_synthesis safeset_control
                safeset_mpc safeset_filter safeset_traffic safeset_formats safeset_jobs safeset_plot safeset_cli
  EXPORT safesetTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
set(SAFESET_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/safeset)
install(EXPORT safesetTargets NAMESPACE safeset:: DESTINATION ${SAFESET_CMAKE_DIR})
include(CMakePackageConfigHelpers)
configure_package_config_file(cmake/safesetConfig.cmake.in ${CMAKE_CURRENT_BINARY_DIR}/safesetConfig.cmake
  INSTALL_DESTINATION ${SAFESET_CMAKE_DIR})
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/safesetConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/safesetConfig.cmake ${CMAKE_CURRENT_BINARY_DIR}/safesetConfigVersion.cmake
  DESTINATION ${SAFESET_CMAKE_DIR})
