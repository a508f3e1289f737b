# FSDIFF_SANITIZE=ON builds everything with AddressSanitizer and
# UndefinedBehaviorSanitizer; the test suite must pass in that configuration
# (tools/test.sh --sanitize).
option(FSDIFF_SANITIZE "Build with ASan + UBSan" OFF)
if(FSDIFF_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer
                      -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
  # GCC 12 reports false -Wmaybe-uninitialized inside libstdc++ (std::regex,
  # std::function) when ASan instruments it; the release build keeps the
  # warning.
  add_compile_options(-Wno-maybe-uninitialized)
endif()
