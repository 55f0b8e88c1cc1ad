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
  CEDPLAN_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  CEDPLAN_BINARY="$<TARGET_FILE:cedplan>")

# One test executable per source module; each Catch2 test case is its own ctest entry.
foreach(module model io analysis simulation report cli)
  file(GLOB test_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${module}/*.cpp)
  if(test_sources)
    add_executable(test_${module} ${test_sources})
    target_link_libraries(test_${module} PRIVATE cedplan_test_main cedplan_test_support)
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
