# The library's layers as CMake targets whose include paths enforce the
# picture of docs/ARCHITECTURE.md.
#
# Sources include a layer's header by the layer's name ("render/film.h").
# Instead of putting src/ on the include path (which would expose every
# layer to every other), each layer NAME gets an include root of its own in
# the build tree, ${FSDIFF_LAYER_ROOT}/NAME, holding one symbolic link NAME
# to the layer's folder. A layer target adds its root as a PUBLIC include
# directory, so exactly the targets that link it see it.

set(FSDIFF_LAYER_ROOT ${CMAKE_CURRENT_BINARY_DIR}/layers)

# include/fsdiff/: the public API, visible to every layer and every program.
add_library(fsdiff_public_headers INTERFACE)
target_include_directories(fsdiff_public_headers INTERFACE
    $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)

# fsdiff_layer_root(NAME DIR): the include root of folder DIR as "NAME/...".
function(fsdiff_layer_root name dir)
  set(link ${FSDIFF_LAYER_ROOT}/${name}/${name})
  file(MAKE_DIRECTORY ${FSDIFF_LAYER_ROOT}/${name})
  # A build directory reused for another source tree must not keep
  # pointing at the old one.
  if(IS_SYMLINK ${link})
    file(READ_SYMLINK ${link} target)
    if(NOT target STREQUAL ${CMAKE_CURRENT_SOURCE_DIR}/${dir})
      file(REMOVE ${link})
    endif()
  endif()
  if(NOT IS_SYMLINK ${link})
    file(CREATE_LINK ${CMAKE_CURRENT_SOURCE_DIR}/${dir} ${link} SYMBOLIC)
  endif()
endfunction()

# fsdiff_add_layer(NAME DIR SOURCES ... [PUBLIC_LINKS ...] [PRIVATE_LINKS ...]):
# an object library fsdiff_layer_NAME of the sources of folder DIR.
function(fsdiff_add_layer name dir)
  cmake_parse_arguments(PARSE_ARGV 2 arg "" "" "SOURCES;PUBLIC_LINKS;PRIVATE_LINKS")
  fsdiff_layer_root(${name} ${dir})
  add_library(fsdiff_layer_${name} OBJECT ${arg_SOURCES})
  set_target_properties(fsdiff_layer_${name} PROPERTIES POSITION_INDEPENDENT_CODE ON)
  target_include_directories(fsdiff_layer_${name} PUBLIC $<BUILD_INTERFACE:${FSDIFF_LAYER_ROOT}/${name}>)
  target_link_libraries(fsdiff_layer_${name} PUBLIC fsdiff_public_headers ${arg_PUBLIC_LINKS}
                                             PRIVATE ${arg_PRIVATE_LINKS})
  fsdiff_set_warnings(fsdiff_layer_${name})
endfunction()

# The CLI's own folder, for its parsing and printing helpers.
fsdiff_layer_root(cli src/cli)
