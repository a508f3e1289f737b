# ctest script: install this build into a staging prefix, then configure,
# build and run examples/minimal against it with find_package(fsdiff).
set(stage ${BUILD_DIR}/package-test/prefix)
set(example ${BUILD_DIR}/package-test/example)
file(REMOVE_RECURSE ${BUILD_DIR}/package-test)
execute_process(COMMAND ${CMAKE_COMMAND} --install ${BUILD_DIR} --prefix ${stage}
                RESULT_VARIABLE rc OUTPUT_QUIET)
if(rc)
  message(FATAL_ERROR "install failed")
endif()
execute_process(COMMAND ${CMAKE_COMMAND} -S ${SOURCE_DIR}/examples/minimal -B ${example} -G ${GENERATOR}
                        -DCMAKE_PREFIX_PATH=${stage} RESULT_VARIABLE rc)
if(rc)
  message(FATAL_ERROR "configuring the example against the installed package failed")
endif()
execute_process(COMMAND ${CMAKE_COMMAND} --build ${example} RESULT_VARIABLE rc)
if(rc)
  message(FATAL_ERROR "building the example failed")
endif()
execute_process(COMMAND ${example}/minimal ${SOURCE_DIR}/tests/inputs/valid_small.gltf
                        ${example}/out.exr RESULT_VARIABLE rc)
if(rc OR NOT EXISTS ${example}/out.exr)
  message(FATAL_ERROR "the example program did not render")
endif()
