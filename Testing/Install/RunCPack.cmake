# cmake -DCPACK=<cpack> -DCONFIG=<build>/CPackConfig.cmake -DOUT=<dir> -DEXPECT=made|refused
#       [-DALLOW_NATIVE=ON] -P RunCPack.cmake
# cpack -G DEB into an emptied folder. `refused`: cpack must fail, saying how to
# configure instead, and leave no package.
file(REMOVE_RECURSE "${OUT}")
set(args -G DEB --config "${CONFIG}" -B "${OUT}")
if(ALLOW_NATIVE)
  list(APPEND args -D CPACK_SCHLIEREN_ALLOW_NATIVE=ON)
endif()
execute_process(COMMAND "${CPACK}" ${args}
  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE out)
message("${out}")
file(GLOB debs "${OUT}/*.deb")
if(EXPECT STREQUAL "refused")
  if(rc EQUAL 0 OR debs OR NOT out MATCHES "SCHLIEREN_NATIVE=OFF")
    message(FATAL_ERROR "cpack packaged a -march=native build (exit ${rc}: ${debs})")
  endif()
elseif(NOT rc EQUAL 0 OR NOT debs)
  message(FATAL_ERROR "cpack failed (${rc})")
endif()
