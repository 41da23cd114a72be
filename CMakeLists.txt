cmake_minimum_required(VERSION 3.22)
project(kosmodyn VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_POSITION_INDEPENDENT_CODE ON)

option(KOSMODYN_BUILD_TESTS "Build the test suite" ON)
option(KOSMODYN_BUILD_BENCH "Build the benchmarks" ON)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(SUNDIALS REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(CLI11 REQUIRED)
find_package(Boost 1.74 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
# ERFA (Debian liberfa-dev) ships no CMake config: sidereal time, Earth rotation, Sun ephemeris.
find_path(ERFA_INCLUDE_DIR erfa.h REQUIRED)
find_library(ERFA_LIBRARY erfa REQUIRED)
# SHA-256 of scenario files for summary.json: GNU Nettle (Debian nettle-dev), which has no
# provider initialisation (OpenSSL 3's cost ~1.3-2 ms on the first digest of every process;
# docs/benchmarks.md, issue 18 §5).
find_path(NETTLE_INCLUDE_DIR nettle/sha2.h REQUIRED)
find_library(NETTLE_LIBRARY nettle REQUIRED)
# The MPI engine of Monte Carlo campaigns (the plugin kosmodyn_mpi.so below, Debian
# libopenmpi-dev): optional, on when MPI is found; without it the engine throws.
# FindMPI's C component needs the C language, which the rest of the project does not use.
include(CheckLanguage)
check_language(C)
if(CMAKE_C_COMPILER)
  enable_language(C)
  find_package(MPI COMPONENTS C QUIET)
endif()
option(KOSMODYN_MPI "Build the MPI engine of Monte Carlo campaigns" ${MPI_C_FOUND})

add_compile_options(-Wall -Wextra -Wpedantic)

# Hardening builds (docs/hardening.md), each in its own build directory (e.g. build-asan/):
#   KOSMODYN_SANITIZE: AddressSanitizer + UndefinedBehaviorSanitizer, every UB report fatal;
#   KOSMODYN_FUZZ: Clang's libFuzzer coverage instrumentation and the fuzz targets in fuzz/.
option(KOSMODYN_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(KOSMODYN_FUZZ "Build the libFuzzer targets in fuzz/ (Clang only)" OFF)
if(KOSMODYN_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()
if(KOSMODYN_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "KOSMODYN_FUZZ needs Clang with libFuzzer (CMAKE_CXX_COMPILER=clang++)")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()

# The library: one folder a layer (see ../shared/design.md and docs/architecture.md).
# Sources are globbed per layer so that new model files need no edit here.
file(GLOB_RECURSE KOSMODYN_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/kosmodyn/*.cpp)
add_library(kosmodyn_core STATIC ${KOSMODYN_SOURCES})
target_include_directories(kosmodyn_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_link_libraries(kosmodyn_core PUBLIC Eigen3::Eigen Boost::boost yaml-cpp nlohmann_json::nlohmann_json
  SUNDIALS::cvode_shared SUNDIALS::arkode_shared SUNDIALS::nvecserial_shared
  SUNDIALS::sunlinsoldense_shared SUNDIALS::sunmatrixdense_shared ${ERFA_LIBRARY} ${NETTLE_LIBRARY} ${CMAKE_DL_LIBS})
target_include_directories(kosmodyn_core SYSTEM PUBLIC ${ERFA_INCLUDE_DIR} ${NETTLE_INCLUDE_DIR})

# Plugins (sim/plugin.hpp, sim/plugin_abi.hpp, issue 18 §5): the MPI engine and the HDF5 store
# are MODULE libraries opened with dlopen only when asked for, so that kosmodyn_core, the CLI and
# the tests link neither Open MPI nor HDF5 (39 of a run's 50 shared libraries, ~11-13 ms of
# every process start). They are built next to the executable (build/kosmodyn_mpi.so) and
# installed to LIBDIR/kosmodyn; they are not dependencies of `kosmodyn`, so the main job
# (scripts/build.sh --main) does not build them. A plugin links no part of kosmodyn_core
# (-Wl,--no-undefined checks it; not with the sanitizers, whose runtime the executable holds).
include(GNUInstallDirs)
set(KOSMODYN_PLUGIN_INSTALL_DIR ${CMAKE_INSTALL_LIBDIR}/kosmodyn)
set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/src/kosmodyn/sim/plugin.cpp PROPERTIES COMPILE_DEFINITIONS
  "KOSMODYN_PLUGIN_INSTALL_DIR=\"${CMAKE_INSTALL_PREFIX}/${KOSMODYN_PLUGIN_INSTALL_DIR}\";KOSMODYN_PLUGIN_BUILD_DIR=\"${CMAKE_CURRENT_BINARY_DIR}\"")
set(KOSMODYN_PLUGINS)
function(kosmodyn_add_plugin name source)
  add_library(${name} MODULE ${source})
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src ${CMAKE_CURRENT_BINARY_DIR}/generated)
  target_link_libraries(${name} PRIVATE nlohmann_json::nlohmann_json ${ARGN})
  set_target_properties(${name} PROPERTIES PREFIX "" CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON
    LIBRARY_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR} LINK_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cmake/plugin.map)
  target_link_options(${name} PRIVATE -Wl,--version-script=${CMAKE_CURRENT_SOURCE_DIR}/cmake/plugin.map)
  if(NOT KOSMODYN_SANITIZE AND NOT KOSMODYN_FUZZ)
    target_link_options(${name} PRIVATE -Wl,--no-undefined)
  endif()
  install(TARGETS ${name} LIBRARY DESTINATION ${KOSMODYN_PLUGIN_INSTALL_DIR})
  set(KOSMODYN_PLUGINS ${KOSMODYN_PLUGINS} ${name} PARENT_SCOPE)
endfunction()
if(KOSMODYN_MPI)
  if(NOT MPI_C_FOUND)
    message(FATAL_ERROR "KOSMODYN_MPI is ON but no MPI was found (Debian: libopenmpi-dev)")
  endif()
  kosmodyn_add_plugin(kosmodyn_mpi src/plugins/mpi_engine.cpp MPI::MPI_C)
  # The core's side says that the engine exists (the other objects keep their ccache entries).
  set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/src/kosmodyn/sim/campaign_mpi.cpp PROPERTIES
    COMPILE_DEFINITIONS KOSMODYN_HAVE_MPI)
endif()
include(${CMAKE_CURRENT_SOURCE_DIR}/data/geomag/geomag.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/cmake/hdf5.cmake)
configure_file(${CMAKE_CURRENT_SOURCE_DIR}/src/kosmodyn/version.hpp.in ${CMAKE_CURRENT_BINARY_DIR}/generated/kosmodyn/version.hpp @ONLY)

# The CLI: main() in apps/kosmodyn.cpp, one file per subcommand in apps/commands/.
file(GLOB KOSMODYN_CLI_COMMANDS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/apps/commands/*.cpp)
add_executable(kosmodyn apps/kosmodyn.cpp ${KOSMODYN_CLI_COMMANDS})
target_link_libraries(kosmodyn PRIVATE kosmodyn_core)
target_link_libraries(kosmodyn PRIVATE CLI11::CLI11)
install(TARGETS kosmodyn RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

if(KOSMODYN_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(KOSMODYN_FUZZ)
  add_subdirectory(fuzz)
endif()
if(KOSMODYN_BUILD_BENCH)
  find_package(benchmark QUIET)
  if(benchmark_FOUND)
    add_subdirectory(bench)
  endif()
endif()
include(${CMAKE_CURRENT_SOURCE_DIR}/report/report.cmake)

# Python bindings (python/CMakeLists.txt; on when pybind11 and python3-dev are found).
add_subdirectory(python)
