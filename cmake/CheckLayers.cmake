# A test (ctest: layers.*) that the include paths enforce the layers: a
# source of the diffraction layer that includes a render header, and a CLI
# source that includes one, must fail with that header missing; a render
# source that includes the layers below must compile. Run as
#   cmake -DBUILD_DIR=<build dir> -P CheckLayers.cmake
foreach(probe fsdiff_probe_allowed fsdiff_probe_forbidden fsdiff_probe_cli)
  execute_process(COMMAND ${CMAKE_COMMAND} --build ${BUILD_DIR} --target ${probe}
                  RESULT_VARIABLE result_${probe} OUTPUT_VARIABLE out_${probe}
                  ERROR_VARIABLE out_${probe})
endforeach()
if(NOT result_fsdiff_probe_allowed EQUAL 0)
  message(FATAL_ERROR "render including lower layers did not compile:\n${out_fsdiff_probe_allowed}")
endif()
if(result_fsdiff_probe_forbidden EQUAL 0)
  message(FATAL_ERROR "diffraction including render compiled: the layers are not enforced")
endif()
# GCC: "No such file or directory"; Clang: "file not found".
set(missing "(No such file|file not found)")
if(NOT out_fsdiff_probe_forbidden MATCHES "render/integrator.h.*${missing}")
  message(FATAL_ERROR "diffraction including render failed, but not for the missing "
                      "include:\n${out_fsdiff_probe_forbidden}")
endif()
if(result_fsdiff_probe_cli EQUAL 0)
  message(FATAL_ERROR "the CLI including render compiled: the CLI is not limited to the public API")
endif()
if(NOT out_fsdiff_probe_cli MATCHES "render/scene_data.h.*${missing}")
  message(FATAL_ERROR "the CLI including render failed, but not for the missing "
                      "include:\n${out_fsdiff_probe_cli}")
endif()
message(STATUS "layers enforced: diffraction and the CLI cannot include render; render includes the layers below")
