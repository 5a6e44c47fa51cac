include(GoogleTest)

# Where the read-only real data lives (../shared beside the project); tests skip with a message
# when it is absent. BLINDNAV_SHARED in the environment overrides it.
set(BLINDNAV_SHARED_DIR "${CMAKE_SOURCE_DIR}/../shared" CACHE PATH "Shared real data for tests")

add_library(blindnav_test_support STATIC support/test_support.cpp)
target_link_libraries(blindnav_test_support PUBLIC GTest::gtest opencv_core)
target_compile_definitions(blindnav_test_support PRIVATE BLINDNAV_SHARED_DIR="${BLINDNAV_SHARED_DIR}")

# The synthetic routes' maps, recorded once per ctest run and read by the programs that walk their
# navigate passes (tests/support/recorded_route.hpp).
set(BLINDNAV_ROUTE_MAPS_DIR "${CMAKE_BINARY_DIR}/route_maps")
add_library(blindnav_test_routes STATIC support/recorded_route.cpp)
target_link_libraries(blindnav_test_routes PUBLIC blindnav_slam blindnav_sim blindnav_eval blindnav_mapfile
                      blindnav_place opencv_imgproc)

# blindnav_test(NAME LABEL [WHOLE] [SERIAL FILTER] [MAKES_ROUTE_MAPS FILTER] [ROUTE_MAPS]
#               SOURCES... LIBS ...)
# WHOLE: one ctest test for the whole program, for suites whose shared setup (recording a map) is
# costly and would otherwise run once per test case.
# SERIAL: the tests matching this gtest filter (for WHOLE, any value: the program) run alone. They
# measure threads keeping up in real time, which tests running beside them on two cores starve
# (threaded L came out 0.66-0.68 % beside them, 0.17-0.21 % alone).
# MAKES_ROUTE_MAPS: the tests matching this filter store the shared route maps (ctest fixture
# route_maps); ROUTE_MAPS: the program's tests read them, so they run after those.
# Every unit test program (`cmake --build B --target unit_tests`): what `make cross-test` builds and
# runs under emulation.
add_custom_target(unit_tests)
function(blindnav_test name label)
  cmake_parse_arguments(T "WHOLE;ROUTE_MAPS" "SERIAL;MAKES_ROUTE_MAPS" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  if(label STREQUAL "unit")
    add_dependencies(unit_tests ${name})
  endif()
  target_link_libraries(${name} PRIVATE blindnav_test_support GTest::gtest_main ${T_LIBS})
  set(maps_env ENVIRONMENT "BLINDNAV_ROUTE_MAPS=${BLINDNAV_ROUTE_MAPS_DIR}")
  set(uses)
  if(T_ROUTE_MAPS)
    set(uses FIXTURES_REQUIRED route_maps ${maps_env})
  endif()
  if(T_WHOLE)
    add_test(NAME ${name} COMMAND ${name} WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
    set_tests_properties(${name} PROPERTIES LABELS ${label} ${uses})
    if(T_SERIAL)
      set_tests_properties(${name} PROPERTIES RUN_SERIAL TRUE)
    endif()
    return()
  endif()
  # The rest: every test not matched by SERIAL or MAKES_ROUTE_MAPS.
  set(others ${T_SERIAL} ${T_MAKES_ROUTE_MAPS})
  if(others)
    list(JOIN others ":" others)
    set(others "-${others}")
  else()
    set(others "*")
  endif()
  gtest_discover_tests(${name} TEST_FILTER "${others}" PROPERTIES LABELS ${label} ${uses}
                       DISCOVERY_TIMEOUT 60 WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  if(T_SERIAL)
    gtest_discover_tests(${name} TEST_FILTER "${T_SERIAL}" PROPERTIES LABELS ${label} RUN_SERIAL TRUE ${uses}
                         DISCOVERY_TIMEOUT 60 WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  endif()
  if(T_MAKES_ROUTE_MAPS)
    gtest_discover_tests(${name} TEST_FILTER "${T_MAKES_ROUTE_MAPS}"
                         PROPERTIES LABELS ${label} FIXTURES_SETUP route_maps ${maps_env}
                         DISCOVERY_TIMEOUT 60 WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  endif()
endfunction()

add_subdirectory(unit)
add_subdirectory(integration)
# The Debian package, made from this build and unpacked into a root of its own (test_deb.sh).
if(NOT CMAKE_CROSSCOMPILING)
  add_test(NAME package_deb COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/package/test_deb.sh ${CMAKE_BINARY_DIR})
  set_tests_properties(package_deb PROPERTIES LABELS integration)
endif()
if(BLINDNAV_BUILD_BENCH)
  add_subdirectory(bench)
endif()
