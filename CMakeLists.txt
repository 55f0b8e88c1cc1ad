cmake_minimum_required(VERSION 3.22)
project(cedplan VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()

option(CEDPLAN_BUILD_TESTS "Build the test suite" ON)
option(CEDPLAN_BUILD_BENCH "Build the benchmarks (Google Benchmark)" OFF)
option(CEDPLAN_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(CEDPLAN_REQUIRE_BROWSER_TEST "Fail configuration when chromium is missing (CI: the HTML report browser check must run)" OFF)
option(CEDPLAN_BUILD_FUZZ "Build the libFuzzer targets in fuzz/ (clang only; ASan + UBSan)" OFF)
if(CEDPLAN_SANITIZE)
  # -O1 after the build type's -O0: Eigen at -O0 made the sanitized suite ~60x slower than the plain
  # one (CI timed out); -O1 is what ASan's documentation recommends. Debug keeps the assertions.
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined -O1)
  add_link_options(-fsanitize=address,undefined)
endif()

# All dependencies are Debian 12 packages (scripts/setup.sh installs them).
find_package(yaml-cpp CONFIG REQUIRED)
find_package(nlohmann_json 3.11 CONFIG REQUIRED)
find_package(valijson CONFIG REQUIRED)
find_package(CLI11 CONFIG REQUIRED)
find_package(Eigen3 3.4 CONFIG REQUIRED)
find_package(Boost 1.74 REQUIRED)
find_package(SUNDIALS 6.4 CONFIG REQUIRED
  COMPONENTS cvode nvecserial sunmatrixdense sunlinsoldense sunmatrixsparse sunlinsolklu)
find_package(PkgConfig REQUIRED)
pkg_check_modules(CLP REQUIRED IMPORTED_TARGET clp)

# Dependencies run one way: model -> io -> analysis -> simulation -> report -> cli.
add_subdirectory(src)

if(CEDPLAN_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(CEDPLAN_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(CEDPLAN_BUILD_FUZZ)
  add_subdirectory(fuzz)
endif()
