# Project warning set: on everywhere, clean build expected.
function(fsdiff_set_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wdouble-promotion -Wshadow
                                           -Wnon-virtual-dtor -Wpedantic)
  if(FSDIFF_WERROR)
    target_compile_options(${target} PRIVATE -Werror)
  endif()
endfunction()
