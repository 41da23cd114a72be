# Optional HDF5 campaign store (src/kosmodyn/sim/campaign_hdf5.cpp, docs/montecarlo.md "HDF5
# store"). Debian's serial C library (libhdf5-dev, scripts/install-deps.sh); Debian also ships
# OpenMPI builds (libhdf5-openmpi-dev), which we do not want: one process writes the file.
# Without HDF5 kosmodyn builds and works as before; `--format hdf5` then says it is not built in.
# Included once from the top-level CMakeLists.txt, after kosmodyn_core and kosmodyn_add_plugin exist.
# FindHDF5 compiles a small C program with the HDF5 compiler wrapper (h5cc), so C is needed.
enable_language(C)
set(HDF5_PREFER_PARALLEL FALSE)
find_package(HDF5 COMPONENTS C QUIET)
set(KOSMODYN_HAVE_HDF5 OFF)
if(HDF5_FOUND AND NOT HDF5_IS_PARALLEL)
  set(KOSMODYN_HAVE_HDF5 ON)
  message(STATUS "kosmodyn: HDF5 ${HDF5_VERSION} (serial, ${HDF5_C_INCLUDE_DIRS}) found: `--format hdf5` is built in")
  # The writer and reader are the plugin kosmodyn_hdf5.so (CMakeLists.txt, "Plugins"): only it
  # sees the HDF5 headers and links HDF5; the core's side gets the define (hdf5_built_in()).
  kosmodyn_add_plugin(kosmodyn_hdf5 src/plugins/hdf5_store.cpp ${HDF5_C_LIBRARIES})
  target_include_directories(kosmodyn_hdf5 SYSTEM PRIVATE ${HDF5_C_INCLUDE_DIRS})
  set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/src/kosmodyn/sim/campaign_hdf5.cpp PROPERTIES
    COMPILE_DEFINITIONS "KOSMODYN_HAVE_HDF5=1")
else()
  message(STATUS "kosmodyn: serial HDF5 not found (libhdf5-dev): `--format hdf5` is not built in")
endif()
