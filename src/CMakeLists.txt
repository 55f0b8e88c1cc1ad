# The library is built as one static library per layer, linked so that dependencies run one
# way (docs/architecture.md):
#   model  <-  analysis  <-  simulation        io -> model
#   report -> model, analysis, simulation      cli -> all
# Each layer compiles against the public headers of itself and of the layers it links, and
# against its own private headers (src/<layer>/) only: CMake gives every layer an include root
# in the build tree holding links to exactly those folders, so a wrong-way #include does not
# build ("cedplan/simulation/...: No such file or directory" from an analysis file).
set(CEDPLAN_LAYER_ROOT ${PROJECT_BINARY_DIR}/layers)

function(cedplan_layer layer)
  cmake_parse_arguments(PARSE_ARGV 1 ARG "" "" "PUBLIC_DEPS;PRIVATE_DEPS")
  set(root ${CEDPLAN_LAYER_ROOT}/${layer})
  file(MAKE_DIRECTORY ${root}/public/cedplan ${root}/private)
  if(NOT EXISTS ${root}/public/cedplan/${layer})
    file(CREATE_LINK ${PROJECT_SOURCE_DIR}/include/cedplan/${layer} ${root}/public/cedplan/${layer} SYMBOLIC)
  endif()
  if(NOT EXISTS ${root}/private/${layer})
    file(CREATE_LINK ${CMAKE_CURRENT_SOURCE_DIR}/${layer} ${root}/private/${layer} SYMBOLIC)
  endif()
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${layer}/*.cpp)
  add_library(cedplan_${layer} STATIC ${sources})
  add_library(cedplan::${layer} ALIAS cedplan_${layer})
  target_compile_features(cedplan_${layer} PUBLIC cxx_std_20)
  target_compile_options(cedplan_${layer} PRIVATE -Wall -Wextra -Wpedantic)
  target_include_directories(cedplan_${layer} PUBLIC ${root}/public PRIVATE ${root}/private)
  target_link_libraries(cedplan_${layer} PUBLIC ${ARG_PUBLIC_DEPS} PRIVATE ${ARG_PRIVATE_DEPS})
endfunction()

cedplan_layer(model)
cedplan_layer(io PUBLIC_DEPS cedplan::model nlohmann_json::nlohmann_json PRIVATE_DEPS yaml-cpp valijson)
cedplan_layer(analysis PUBLIC_DEPS cedplan::model PRIVATE_DEPS Boost::boost PkgConfig::CLP Eigen3::Eigen)
cedplan_layer(simulation PUBLIC_DEPS cedplan::analysis
  PRIVATE_DEPS Eigen3::Eigen SUNDIALS::cvode_shared SUNDIALS::nvecserial_shared
               SUNDIALS::sunmatrixdense_shared SUNDIALS::sunlinsoldense_shared
               SUNDIALS::sunmatrixsparse_shared SUNDIALS::sunlinsolklu_shared)
cedplan_layer(report PUBLIC_DEPS cedplan::simulation nlohmann_json::nlohmann_json PRIVATE_DEPS Boost::boost)

# Boost.Graph's Kamada-Kawai (via its Johnson/Bellman-Ford shortest paths) trips GCC 12's
# -Wmaybe-uninitialized inside Boost's own iterator code, pages of it per build; only this file.
set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/report/network_layout.cpp
  PROPERTIES COMPILE_OPTIONS -Wno-maybe-uninitialized)

# --- io: embedded JSON Schema ----------------------------------------------------------
# The binary must validate input from any working directory, so schemas/network.schema.json
# (and schemas/configuration.schema.json) is compiled into the library: configure_file pastes it as a raw string literal into a
# generated .cpp (template src/io/embedded_schema.cpp.in). Editing the schema re-runs CMake.
set(CEDPLAN_NETWORK_SCHEMA_FILE ${PROJECT_SOURCE_DIR}/schemas/network.schema.json)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${CEDPLAN_NETWORK_SCHEMA_FILE})
file(READ ${CEDPLAN_NETWORK_SCHEMA_FILE} CEDPLAN_NETWORK_SCHEMA_TEXT)
set(CEDPLAN_CONFIGURATION_SCHEMA_FILE ${PROJECT_SOURCE_DIR}/schemas/configuration.schema.json)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${CEDPLAN_CONFIGURATION_SCHEMA_FILE})
file(READ ${CEDPLAN_CONFIGURATION_SCHEMA_FILE} CEDPLAN_CONFIGURATION_SCHEMA_TEXT)
configure_file(${CMAKE_CURRENT_SOURCE_DIR}/io/embedded_schema.cpp.in
               ${CMAKE_CURRENT_BINARY_DIR}/generated/embedded_schema.cpp @ONLY)
target_sources(cedplan_io PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated/embedded_schema.cpp)
target_compile_definitions(cedplan_io PRIVATE CEDPLAN_SCHEMA_DIR="${PROJECT_SOURCE_DIR}/schemas")

# Everything the library offers, for the tests, benchmarks and fuzz targets (which may also
# include every layer's private headers under src/).
add_library(cedplan_core INTERFACE)
add_library(cedplan::core ALIAS cedplan_core)
target_link_libraries(cedplan_core INTERFACE cedplan::io cedplan::report)
target_include_directories(cedplan_core INTERFACE ${PROJECT_SOURCE_DIR}/include ${PROJECT_SOURCE_DIR}/src)

add_subdirectory(cli)
