# ctest "architecture: ...": the layers of docs/architecture.md hold, and the build enforces them.
#  1. Every #include of a cedplan header in src/<layer>/ and include/cedplan/<layer>/ names the
#     layer itself or one it may use (the table below, the same as tests/CMakeLists.txt's).
#  2. Each probe target of tests/CMakeLists.txt is built: the ALLOWED ones must build, the
#     REFUSED ones must fail because the header is not found (a wrong-way include does not build).
# Run as: cmake -DSOURCE_DIR=... -DBUILD_DIR=... -DALLOWED=a,b -DREFUSED=c,d -P check_layers.cmake
cmake_policy(SET CMP0057 NEW)
set(allowed_model model)
set(allowed_io io model)
set(allowed_analysis analysis model)
set(allowed_simulation simulation analysis model)
set(allowed_report report simulation analysis model)
set(layers model io analysis simulation report)

set(failures "")
foreach(layer ${layers})
  file(GLOB_RECURSE files ${SOURCE_DIR}/src/${layer}/*.cpp ${SOURCE_DIR}/src/${layer}/*.hpp
       ${SOURCE_DIR}/include/cedplan/${layer}/*.hpp)
  foreach(file ${files})
    file(STRINGS ${file} includes REGEX "^#include \"(cedplan/)?(model|io|analysis|simulation|report|cli)/")
    foreach(line ${includes})
      string(REGEX REPLACE "^#include \"(cedplan/)?([a-z]+)/.*" "\\2" used "${line}")
      if(NOT used IN_LIST allowed_${layer})
        list(APPEND failures "${file}: ${line} (layer ${layer} may use: ${allowed_${layer}})")
      endif()
    endforeach()
  endforeach()
endforeach()

string(REPLACE "," ";" allowed_probes "${ALLOWED}")
string(REPLACE "," ";" refused_probes "${REFUSED}")
foreach(probe ${allowed_probes} ${refused_probes})
  execute_process(COMMAND ${CMAKE_COMMAND} --build ${BUILD_DIR} --target ${probe}
                  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  string(FIND "${out}${err}" "No such file or directory" missing)
  if(probe IN_LIST allowed_probes AND NOT rc EQUAL 0)
    list(APPEND failures "${probe} should build and does not:\n${out}${err}")
  elseif(probe IN_LIST refused_probes AND (rc EQUAL 0 OR missing EQUAL -1))
    list(APPEND failures "${probe} should fail with a missing header, but rc = ${rc}:\n${out}${err}")
  endif()
endforeach()

if(failures)
  list(JOIN failures "\n  " text)
  message(FATAL_ERROR "layering violated:\n  ${text}")
endif()
list(LENGTH allowed_probes n_allowed)
list(LENGTH refused_probes n_refused)
message(STATUS "layers hold: ${n_allowed} allowed includes build, ${n_refused} wrong-way includes do not")
