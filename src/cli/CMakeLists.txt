# cli: the command table (main.cpp) over a static library of one function per command.
file(GLOB cli_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
list(REMOVE_ITEM cli_sources ${CMAKE_CURRENT_SOURCE_DIR}/main.cpp)
add_library(cedplan_cli STATIC ${cli_sources})
target_compile_features(cedplan_cli PUBLIC cxx_std_20)
target_compile_options(cedplan_cli PRIVATE -Wall -Wextra -Wpedantic)
target_include_directories(cedplan_cli PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(cedplan_cli PUBLIC cedplan::io cedplan::report CLI11::CLI11)

add_executable(cedplan main.cpp)
target_compile_options(cedplan PRIVATE -Wall -Wextra -Wpedantic)
target_link_libraries(cedplan PRIVATE cedplan_cli)
set_target_properties(cedplan PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
