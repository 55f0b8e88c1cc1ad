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

# Boost.Graph's Kamada-Kawai (via its Johnson/Bellman-Ford shortest paths) trips GCC 12's
# -Wmaybe-uninitialized inside Boost's own iterator code, pages of it per build; only this file.
set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/report/network_layout.cpp
  PROPERTIES COMPILE_OPTIONS -Wno-maybe-uninitialized)

add_subdirectory(cli)

# --- io: embedded JSON Schema ----------------------------------------------------------
# The binary must validate input from any working directory, so schemas/network.schema.json
# is compiled into the library: configure_file pastes it as a raw string literal into a
# generated .cpp (template src/io/embedded_schema.cpp.in). Editing the schema re-runs CMake.
set(CEDPLAN_NETWORK_SCHEMA_FILE ${PROJECT_SOURCE_DIR}/schemas/network.schema.json)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${CEDPLAN_NETWORK_SCHEMA_FILE})
file(READ ${CEDPLAN_NETWORK_SCHEMA_FILE} CEDPLAN_NETWORK_SCHEMA_TEXT)
configure_file(${CMAKE_CURRENT_SOURCE_DIR}/io/embedded_schema.cpp.in
               ${CMAKE_CURRENT_BINARY_DIR}/generated/embedded_schema.cpp @ONLY)
target_sources(cedplan_core PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated/embedded_schema.cpp)
