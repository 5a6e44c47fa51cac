include(GoogleTest)

# Where the read-only real data lives (../shared beside the project); tests skip with a message
# when it is absent. BLINDNAV_SHARED in the environment overrides it.
set(BLINDNAV_SHARED_DIR "${CMAKE_SOURCE_DIR}/../shared" CACHE PATH "Shared real data for tests")

add_library(blindnav_test_support STATIC support/test_support.cpp)
target_link_libraries(blindnav_test_support PUBLIC GTest::gtest opencv_core)
target_compile_definitions(blindnav_test_support PRIVATE BLINDNAV_SHARED_DIR="${BLINDNAV_SHARED_DIR}")

# blindnav_test(NAME LABEL [WHOLE] [SERIAL FILTER] SOURCES... LIBS ...)
# WHOLE: one ctest test for the whole program, for suites whose shared setup (recording a map) is
# costly and would otherwise run once per test case.
# SERIAL: the tests matching this gtest filter (for WHOLE, any value: the program) run alone. They
# measure threads keeping up in real time, which tests running beside them on two cores starve
# (threaded L came out 0.66-0.68 % beside them, 0.17-0.21 % alone).
function(blindnav_test name label)
  cmake_parse_arguments(T "WHOLE" "SERIAL" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE blindnav_test_support GTest::gtest_main ${T_LIBS})
  if(T_WHOLE)
    add_test(NAME ${name} COMMAND ${name} WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
    set_tests_properties(${name} PROPERTIES LABELS ${label})
    if(T_SERIAL)
      set_tests_properties(${name} PROPERTIES RUN_SERIAL TRUE)
    endif()
  elseif(T_SERIAL)
    gtest_discover_tests(${name} TEST_FILTER "-${T_SERIAL}" PROPERTIES LABELS ${label} DISCOVERY_TIMEOUT 60
                         WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
    gtest_discover_tests(${name} TEST_FILTER "${T_SERIAL}" PROPERTIES LABELS ${label} RUN_SERIAL TRUE
                         DISCOVERY_TIMEOUT 60 WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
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
