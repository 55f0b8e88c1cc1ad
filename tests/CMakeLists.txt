find_package(Catch2 2 CONFIG REQUIRED)
include(Catch)

# Catch2's main, compiled once.
add_library(cedplan_test_main OBJECT support/catch_main.cpp)
target_link_libraries(cedplan_test_main PUBLIC Catch2::Catch2)

# Shared test helpers (network generators, brute-force oracles, paths).
file(GLOB support_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/support/*.cpp)
list(REMOVE_ITEM support_sources ${CMAKE_CURRENT_SOURCE_DIR}/support/catch_main.cpp)
add_library(cedplan_test_support STATIC ${support_sources})
target_include_directories(cedplan_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(cedplan_test_support PUBLIC cedplan::core Catch2::Catch2 valijson)
target_compile_definitions(cedplan_test_support PUBLIC
  CEDPLAN_SANITIZED_BUILD=$<BOOL:${CEDPLAN_SANITIZE}>
  CEDPLAN_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  CEDPLAN_BINARY="$<TARGET_FILE:cedplan>")

# One test executable per source module; each Catch2 test case is its own ctest entry.
foreach(module model io analysis simulation report cli)
  file(GLOB test_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${module}/*.cpp)
  if(test_sources)
    add_executable(test_${module} ${test_sources})
    target_link_libraries(test_${module} PRIVATE cedplan_test_main cedplan_test_support Eigen3::Eigen)  # Eigen: independent oracles
    target_compile_options(test_${module} PRIVATE -Wall -Wextra)
    add_dependencies(test_${module} cedplan)
    catch_discover_tests(test_${module} TEST_PREFIX "${module}: "
      WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  endif()
endforeach()

# The HTML reports of the examples rendered in headless Chromium (scripts/check-report-in-browser.sh):
# registered when Debian's chromium is found; CI sets CEDPLAN_REQUIRE_BROWSER_TEST so that a missing
# browser fails configuration instead of skipping silently. Not in the sanitizer build (it checks the
# rendering, not memory, and would only run the slower binary).
find_program(CEDPLAN_CHROMIUM chromium)
if(CEDPLAN_REQUIRE_BROWSER_TEST AND NOT CEDPLAN_CHROMIUM)
  message(FATAL_ERROR "CEDPLAN_REQUIRE_BROWSER_TEST is ON but chromium was not found (apt-get install chromium)")
endif()
if(CEDPLAN_CHROMIUM AND NOT CEDPLAN_SANITIZE)
  set(browser_test "report: every example's HTML report renders in headless Chromium with its diagram and plots")
  add_test(NAME "${browser_test}"
           COMMAND ${PROJECT_SOURCE_DIR}/scripts/check-report-in-browser.sh ${PROJECT_BINARY_DIR}
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties("${browser_test}" PROPERTIES ENVIRONMENT "CHROMIUM=${CEDPLAN_CHROMIUM}" TIMEOUT 900)
endif()

# The layers of docs/architecture.md. For every pair of layers, a probe target linked like the
# layer (PRIVATE cedplan::<layer>) includes one header of the other layer: it must build when
# the layer may use the other and fail with "No such file or directory" when it may not. The
# probes are EXCLUDE_FROM_ALL; the test builds each one (tests/architecture/check_layers.cmake),
# and also checks every #include in src/ and include/ against the same table.
set(layer_uses_model model)
set(layer_uses_io io model)
set(layer_uses_analysis analysis model)
set(layer_uses_simulation simulation analysis model)
set(layer_uses_report report simulation analysis model)
set(layer_probe_model cedplan/model/ids.hpp)
set(layer_probe_io cedplan/io/input_limits.hpp)
set(layer_probe_analysis cedplan/analysis/bound_method.hpp)
set(layer_probe_simulation cedplan/simulation/tolerances.hpp)
set(layer_probe_report cedplan/report/plot_axes.hpp)
set(layer_probes_allowed "")
set(layer_probes_refused "")
foreach(layer model io analysis simulation report)
  foreach(other model io analysis simulation report)
    set(probe layer_probe_${layer}_uses_${other})
    file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/layer_probes/${probe}.cpp "#include \"${layer_probe_${other}}\"\n")
    add_library(${probe} OBJECT EXCLUDE_FROM_ALL ${CMAKE_CURRENT_BINARY_DIR}/layer_probes/${probe}.cpp)
    target_link_libraries(${probe} PRIVATE cedplan::${layer})
    if(other IN_LIST layer_uses_${layer})
      list(APPEND layer_probes_allowed ${probe})
    else()
      list(APPEND layer_probes_refused ${probe})
    endif()
  endforeach()
endforeach()
string(REPLACE ";" "," layer_probes_allowed "${layer_probes_allowed}")
string(REPLACE ";" "," layer_probes_refused "${layer_probes_refused}")
add_test(NAME "architecture: every layer includes only the layers below it, and the build refuses a wrong-way include"
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DBUILD_DIR=${PROJECT_BINARY_DIR}
          -DALLOWED=${layer_probes_allowed} -DREFUSED=${layer_probes_refused}
          -P ${CMAKE_CURRENT_SOURCE_DIR}/architecture/check_layers.cmake)
