cmake_minimum_required(VERSION 3.25)
project(mavmpc VERSION 0.1.0 DESCRIPTION "Model-predictive trajectory tracking for multirotors"
        LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(MAVMPC_BUILD_TESTS "Build the GoogleTest suite" ON)
option(MAVMPC_BUILD_BENCHMARKS "Build the Google Benchmark programs" ON)
option(MAVMPC_BUILD_APPS "Build the mavmpc command-line program" ON)
option(MAVMPC_WERROR "Treat compiler warnings as errors" OFF)
option(MAVMPC_FUZZ "Build the libFuzzer targets of the file loaders (clang only; see fuzz/)" OFF)
option(MAVMPC_BUILD_PYTHON
       "Build the Python module (python/) when Python 3 and pybind11 are found" ON)
option(MAVMPC_PYTHON_REQUIRED
       "Fail the configure when the Python module cannot be built (the pip build sets it)" OFF)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
# Mustache, header-only (Debian: libkainjow-mustache-dev): the report templates of config/reports/.
find_path(MAVMPC_MUSTACHE_INCLUDE_DIR kainjow/mustache.hpp)
if(NOT MAVMPC_MUSTACHE_INCLUDE_DIR)
  message(FATAL_ERROR "kainjow/mustache.hpp not found: install libkainjow-mustache-dev "
                      "(scripts/install_deps.sh does)")
endif()

set(MAVMPC_WARNINGS -Wall -Wextra)
if(MAVMPC_WERROR)
  list(APPEND MAVMPC_WARNINGS -Werror)
endif()

# Library: every source under src/ (one folder per part, see docs/design.md).
file(GLOB_RECURSE MAVMPC_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(mavmpc ${MAVMPC_SOURCES})
add_library(mavmpc::mavmpc ALIAS mavmpc)
target_include_directories(mavmpc
  PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
# nlohmann-json is header-only and used only inside the library: not part of the installed
# link interface, so a consumer of the installed package does not need it (issue #16).
# yaml-cpp is: the library is static, and its file loaders call yaml-cpp.
target_link_libraries(mavmpc PUBLIC Eigen3::Eigen
                      PRIVATE yaml-cpp $<BUILD_INTERFACE:nlohmann_json::nlohmann_json>)
target_include_directories(mavmpc SYSTEM PRIVATE ${MAVMPC_MUSTACHE_INCLUDE_DIR})
target_compile_options(mavmpc PRIVATE ${MAVMPC_WARNINGS})
# Data files compiled into the library (src/core/embedded_files.hpp): the paper's published
# figures, the weights of its authors' public release, and the reports' templates.
file(GLOB MAVMPC_REPORT_TEMPLATES RELATIVE ${CMAKE_CURRENT_SOURCE_DIR} CONFIGURE_DEPENDS
     ${CMAKE_CURRENT_SOURCE_DIR}/config/reports/*.md)
set(MAVMPC_EMBEDDED_FILES config/paper/kamel2017.yaml config/released/linear_mpc_firefly.yaml
                          config/released/nonlinear_mpc_neo11.yaml ${MAVMPC_REPORT_TEMPLATES})
set(MAVMPC_EMBEDDED_ENTRIES "")
foreach(file IN LISTS MAVMPC_EMBEDDED_FILES)
  file(READ ${CMAKE_CURRENT_SOURCE_DIR}/${file} text)
  if(text MATCHES "\\)mavmpc_embedded\"")
    message(FATAL_ERROR "${file}: holds the raw-string delimiter )mavmpc_embedded\"")
  endif()
  string(APPEND MAVMPC_EMBEDDED_ENTRIES
         "      {\"${file}\", R\"mavmpc_embedded(${text})mavmpc_embedded\"},\n")
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${file})
endforeach()
configure_file(cmake/embedded_files.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/generated/embedded_files.cpp
               @ONLY)
target_sources(mavmpc PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated/embedded_files.cpp)
# The library never reads errno after a math call: sqrt becomes one instruction (the Cholesky
# of the NMPC's QP takes 60 per tick) and sin/cos skip the error path.
target_compile_options(mavmpc PRIVATE -fno-math-errno)
set_target_properties(mavmpc PROPERTIES POSITION_INDEPENDENT_CODE ON)

if(MAVMPC_BUILD_APPS)
  add_subdirectory(apps)
endif()

# The fuzz entry (fuzz/fuzz_entry.cpp) is shared by the libFuzzer targets and the regression test.
if(MAVMPC_BUILD_TESTS OR MAVMPC_FUZZ)
  add_subdirectory(fuzz)
endif()

if(MAVMPC_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

if(MAVMPC_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()

if(MAVMPC_BUILD_PYTHON)
  # Debian's interpreter (the one python3-numpy, -pytest and -distributed install into) unless
  # another is chosen with -DPython3_EXECUTABLE=...
  if(NOT Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
    set(Python3_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "Python interpreter of the module")
  endif()
  find_package(Python3 3.7 COMPONENTS Interpreter Development.Module)
  if(Python3_FOUND)
    find_package(pybind11 2.6 CONFIG)
  endif()
  if(Python3_FOUND AND pybind11_FOUND)
    add_subdirectory(python)
  elseif(MAVMPC_PYTHON_REQUIRED)
    if(NOT Python3_FOUND)
      message(FATAL_ERROR "mavmpc: no C headers for ${Python3_EXECUTABLE} (on Debian: apt "
                          "install python3-dev)")
    endif()
    message(FATAL_ERROR "mavmpc: pybind11 >= 2.6 not found (on Debian: apt install "
                        "pybind11-dev; or give -Dpybind11_DIR=<folder of pybind11Config.cmake>)")
  else()
    message(STATUS "mavmpc: Python module not built (needs python3-dev and pybind11-dev)")
  endif()
endif()

# Install and export mavmpc::mavmpc for find_package(mavmpc).
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)
install(TARGETS mavmpc EXPORT mavmpcTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/mavmpc DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(DIRECTORY config/ DESTINATION ${CMAKE_INSTALL_DATADIR}/mavmpc/config)
# Every plot script the CLI runs by default (compare: report, sweeps, latency; sysid), so an
# installed mavmpc draws the same plots as the source tree (tests/consumer checks the list).
install(FILES scripts/plot_compare.py scripts/plot_sweeps.py scripts/plot_latency.py
              scripts/plot_setup.py scripts/plot_sysid.py
        DESTINATION ${CMAKE_INSTALL_DATADIR}/mavmpc/scripts)
install(EXPORT mavmpcTargets NAMESPACE mavmpc::
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/mavmpc)
# The installed data directory (config/vehicles, config/scenarios, config/faults, scripts/):
# find_package(mavmpc) sets mavmpc_DATA_DIR to it.
set(MAVMPC_INSTALL_DATADIR ${CMAKE_INSTALL_DATADIR}/mavmpc)
configure_package_config_file(cmake/mavmpcConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/mavmpcConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/mavmpc
  PATH_VARS MAVMPC_INSTALL_DATADIR)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/mavmpcConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/mavmpcConfig.cmake
              ${CMAKE_CURRENT_BINARY_DIR}/mavmpcConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/mavmpc)
