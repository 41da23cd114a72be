find_package(GTest REQUIRED)
include(GoogleTest)
# One test executable per subfolder of tests/ (test_math, test_models, test_sim, ...), so that
# work on one layer rebuilds only its own tests. Every *.cpp in a folder joins its executable.
file(GLOB KOSMODYN_TEST_DIRS LIST_DIRECTORIES true CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*)
foreach(dir ${KOSMODYN_TEST_DIRS})
  if(IS_DIRECTORY ${dir})
    get_filename_component(name ${dir} NAME)
    file(GLOB srcs CONFIGURE_DEPENDS ${dir}/*.cpp)
    # The WMM tests need data/geomag/node_modules (data/geomag/geomag.cmake).
    if(NOT KOSMODYN_HAVE_WMM)
      list(FILTER srcs EXCLUDE REGEX "test_wmm\\.cpp$")
    endif()
    if(srcs)
      add_executable(test_${name} ${srcs})
      target_link_libraries(test_${name} PRIVATE kosmodyn_core GTest::gtest GTest::gtest_main)
      target_compile_definitions(test_${name} PRIVATE
        KOSMODYN_SOURCE_DIR="${PROJECT_SOURCE_DIR}" KOSMODYN_BINARY="$<TARGET_FILE:kosmodyn>")
      # The tests that run a campaign under mpirun or write an HDF5 store, in process or through
      # the CLI, find the plugins in the build tree (sim/plugin.hpp): build them first.
      if(name MATCHES "^(montecarlo|montecarlo_cluster|montecarlo_store|cli|report|startup)$" AND KOSMODYN_PLUGINS)
        add_dependencies(test_${name} ${KOSMODYN_PLUGINS})
      endif()
      gtest_discover_tests(test_${name} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS ${name})
      list(APPEND KOSMODYN_TEST_BINARIES $<TARGET_FILE:test_${name}>)
    endif()
  endif()
endforeach()

# Every test that docs/validation.md names exists in one of the executables above (issue 19).
find_package(Python3 COMPONENTS Interpreter QUIET)
if(Python3_Interpreter_FOUND)
  add_test(NAME validation_doc_names
           COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/tools/check_validation_names.py
                   ${PROJECT_SOURCE_DIR}/docs/validation.md ${KOSMODYN_TEST_BINARIES})
  set_tests_properties(validation_doc_names PROPERTIES LABELS "docs")
endif()
