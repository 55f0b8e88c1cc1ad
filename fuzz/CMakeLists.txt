# libFuzzer targets (docs/reliability.md "Fuzzing"; scripts/fuzz.sh builds and runs them).
# Everything cedplan compiles is instrumented for coverage and checked by AddressSanitizer and
# UndefinedBehaviorSanitizer; the Debian shared libraries (yaml-cpp, CLP, SUNDIALS) are not.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "CEDPLAN_BUILD_FUZZ needs clang (libFuzzer): configure with CC=clang-14 CXX=clang++-14")
endif()

set(CEDPLAN_FUZZ_SANITIZERS -fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
foreach(layer model io analysis simulation report)
  target_compile_options(cedplan_${layer} PRIVATE -fsanitize=fuzzer-no-link ${CEDPLAN_FUZZ_SANITIZERS})
endforeach()
target_link_options(cedplan_core INTERFACE -fsanitize=address,undefined)

# The per-input entry points, shared with the replay tests (tests/*/test_fuzz_regressions.cpp).
add_library(cedplan_fuzz_entry_points STATIC ${PROJECT_SOURCE_DIR}/tests/support/fuzz_entry_points.cpp)
target_include_directories(cedplan_fuzz_entry_points PUBLIC ${PROJECT_SOURCE_DIR}/tests)
target_compile_options(cedplan_fuzz_entry_points PRIVATE -fsanitize=fuzzer-no-link ${CEDPLAN_FUZZ_SANITIZERS}
                       -Wall -Wextra -Wpedantic)
target_link_libraries(cedplan_fuzz_entry_points PUBLIC cedplan::core)

foreach(target fuzz_network_yaml fuzz_matpower fuzz_design)
  add_executable(${target} ${target}.cpp)
  target_compile_options(${target} PRIVATE -fsanitize=fuzzer ${CEDPLAN_FUZZ_SANITIZERS} -Wall -Wextra -Wpedantic)
  target_link_options(${target} PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_libraries(${target} PRIVATE cedplan_fuzz_entry_points)
endforeach()
