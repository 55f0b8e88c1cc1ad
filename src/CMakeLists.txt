# One core library; each module directory contributes its sources.
add_library(cedplan_core)
add_library(cedplan::core ALIAS cedplan_core)
target_compile_features(cedplan_core PUBLIC cxx_std_20)
target_include_directories(cedplan_core
  PUBLIC  ${PROJECT_SOURCE_DIR}/include
  PRIVATE ${PROJECT_SOURCE_DIR}/src)
target_compile_options(cedplan_core PRIVATE -Wall -Wextra -Wpedantic)
target_compile_definitions(cedplan_core PRIVATE
  CEDPLAN_SCHEMA_DIR="${PROJECT_SOURCE_DIR}/schemas")
target_link_libraries(cedplan_core
  PUBLIC  nlohmann_json::nlohmann_json
  PRIVATE yaml-cpp valijson Eigen3::Eigen Boost::boost PkgConfig::CLP
          SUNDIALS::cvode_shared SUNDIALS::nvecserial_shared
          SUNDIALS::sunmatrixdense_shared SUNDIALS::sunlinsoldense_shared
          SUNDIALS::sunmatrixsparse_shared SUNDIALS::sunlinsolklu_shared)

# Modules, in dependency order. Each lists its files with a glob so that
# adding a file to a module needs no edit here.
foreach(module model io analysis simulation report)
  file(GLOB module_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${module}/*.cpp)
  target_sources(cedplan_core PRIVATE ${module_sources})
endforeach()

add_subdirectory(cli)
