include(GoogleTest)

# Where the read-only real data lives (../shared beside the project); tests skip with a message
# when it is absent. BLINDNAV_SHARED in the environment overrides it.
set(BLINDNAV_SHARED_DIR "${CMAKE_SOURCE_DIR}/../shared" CACHE PATH "Shared real data for tests")

add_library(blindnav_test_support STATIC support/test_support.cpp)
target_link_libraries(blindnav_test_support PUBLIC GTest::gtest opencv_core)
target_compile_definitions(blindnav_test_support PRIVATE BLINDNAV_SHARED_DIR="${BLINDNAV_SHARED_DIR}")

# blindnav_test(NAME LABEL [WHOLE] SOURCES... LIBS ...)
# WHOLE: one ctest test for the whole program, for suites whose shared setup (recording a map) is
# costly and would otherwise run once per test case.
function(blindnav_test name label)
  cmake_parse_arguments(T "WHOLE" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE blindnav_test_support GTest::gtest_main ${T_LIBS})
  if(T_WHOLE)
    add_test(NAME ${name} COMMAND ${name} WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
    set_tests_properties(${name} PROPERTIES LABELS ${label})
  else()
    gtest_discover_tests(${name} PROPERTIES LABELS ${label} DISCOVERY_TIMEOUT 60
                         WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  endif()
endfunction()

add_subdirectory(unit)
add_subdirectory(integration)
if(BLINDNAV_BUILD_BENCH)
  add_subdirectory(bench)
endif()
