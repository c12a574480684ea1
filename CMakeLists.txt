cmake_minimum_required(VERSION 3.22)
project(tenon VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(TENON_BUILD_TESTS "Build the GoogleTest suite" ON)
option(TENON_BUILD_BENCHMARKS "Build the Google Benchmark programs" ON)
option(TENON_BUILD_FUZZERS "Build the libFuzzer targets of tests/fuzz (needs clang++)" OFF)
include(cmake/python.cmake)  # TENON_BUILD_PYTHON, on when pybind11 and Python are found

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(fcl REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(assimp REQUIRED)
include(GNUInstallDirs)

# Every module target compiles with the same warnings; a warning in our code is a defect.
add_library(tenon_warnings INTERFACE)
target_compile_options(tenon_warnings INTERFACE -Wall -Wextra -Wpedantic -Wno-deprecated-copy)

# Records a module's declared dependencies (targets), for the layering test.
function(tenon_declare_module name)
  cmake_parse_arguments(ARG "" "" "DEPENDS;PRIVATE_DEPENDS" ${ARGN})
  set_property(GLOBAL APPEND PROPERTY TENON_DECLARED_MODULES ${name})
  set_property(GLOBAL PROPERTY TENON_MODULE_${name}_DEPENDS ${ARG_DEPENDS})
  set_property(GLOBAL PROPERTY TENON_MODULE_${name}_PRIVATE_DEPENDS ${ARG_PRIVATE_DEPENDS})
endfunction()

# A module: one static library whose headers live under src/tenon/<module>/.
function(tenon_module name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPENDS;PRIVATE_DEPENDS" ${ARGN})
  add_library(tenon_${name} STATIC ${ARG_SOURCES})
  add_library(tenon::${name} ALIAS tenon_${name})
  target_include_directories(tenon_${name} PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/src>
                                                  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  set_target_properties(tenon_${name} PROPERTIES EXPORT_NAME ${name})
  target_link_libraries(tenon_${name} PUBLIC ${ARG_DEPENDS} PRIVATE ${ARG_PRIVATE_DEPENDS} tenon_warnings)
  tenon_declare_module(${name} DEPENDS ${ARG_DEPENDS} PRIVATE_DEPENDS ${ARG_PRIVATE_DEPENDS})
endfunction()

# The declared module graph as text, one module a line ("module NAME depends ... private ..."),
# after the module order ("order ..."). tests/layering checks every #include against it.
function(tenon_write_module_graph path)
  list(JOIN ARGN " " order)
  set(text "order ${order}\n")
  get_property(declared GLOBAL PROPERTY TENON_DECLARED_MODULES)
  foreach(name ${declared})
    get_property(depends GLOBAL PROPERTY TENON_MODULE_${name}_DEPENDS)
    get_property(private GLOBAL PROPERTY TENON_MODULE_${name}_PRIVATE_DEPENDS)
    list(JOIN depends " " depends)
    list(JOIN private " " private)
    string(APPEND text "module ${name} depends ${depends} private ${private}\n")
  endforeach()
  file(WRITE ${path} "${text}")
endfunction()

configure_file(src/tenon/core/version.h.in ${PROJECT_BINARY_DIR}/generated/tenon/core/version.h @ONLY)

# Before the modules, so that they are instrumented for the fuzzers too.
if(TENON_BUILD_FUZZERS)
  include(tests/fuzz/fuzzers.cmake)
endif()

# Modules in dependency order: each may use only the ones above it.
set(TENON_MODULES core geometry robot scene plan domain csp planners execution exchange io validate viewer experiments cli)
foreach(module ${TENON_MODULES})
  if(EXISTS ${PROJECT_SOURCE_DIR}/src/tenon/${module}/CMakeLists.txt)
    add_subdirectory(src/tenon/${module})
  endif()
endforeach()
tenon_write_module_graph(${PROJECT_BINARY_DIR}/module_graph.txt ${TENON_MODULES})
if(TENON_BUILD_PYTHON)
  add_subdirectory(src/python)
endif()
include(cmake/install.cmake)  # cmake --install: headers, libraries, tenon, the package config
include(cmake/package.cmake)  # cpack -G DEB

if(TENON_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()
if(TENON_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()
