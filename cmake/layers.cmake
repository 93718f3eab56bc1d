# The library's layers, each one static library whose sources see only the
# headers of the layers it is declared to depend on (directly or not): a
# wrong-way include does not compile. Headers live in include/limbmatch/LAYER/
# (public) and src/LAYER/ (internal to the layer); each layer's compiler
# include path is a staged folder of links to just its allowed header folders.
#
#   limbmatch_layer(NAME SOURCES ... [LAYERS lower ...]
#                   [PUBLIC deps ...] [PRIVATE deps ...])
#
# A static library carries its PRIVATE link dependencies to whoever links it
# (as $<LINK_ONLY:...>), so the installed package asks its users to find them
# (cmake/limbmatchConfig.cmake.in): wrap a header-only one that nobody links
# as $<BUILD_INTERFACE:...>. Each layer is installed and exported as
# limbmatch::layer_NAME, an implementation detail of limbmatch::limbmatch.

set(LIMBMATCH_LAYERS "")
set(LIMBMATCH_GENERATED_INCLUDE ${CMAKE_CURRENT_BINARY_DIR}/generated/include)

function(limbmatch_layer name)
  cmake_parse_arguments(L "" "" "SOURCES;LAYERS;PUBLIC;PRIVATE" ${ARGN})
  # The layer sees itself and, transitively, the layers below it.
  set(seen ${name})
  foreach(dep IN LISTS L_LAYERS)
    list(APPEND seen ${dep} ${LIMBMATCH_LAYER_${dep}_SEES})
  endforeach()
  list(REMOVE_DUPLICATES seen)
  set(LIMBMATCH_LAYER_${name}_SEES ${seen} PARENT_SCOPE)

  set(stage ${CMAKE_CURRENT_BINARY_DIR}/layers/${name}/include/limbmatch)
  file(REMOVE_RECURSE ${CMAKE_CURRENT_BINARY_DIR}/layers/${name})
  file(MAKE_DIRECTORY ${stage})
  foreach(layer IN LISTS seen)
    file(CREATE_LINK ${PROJECT_SOURCE_DIR}/include/limbmatch/${layer} ${stage}/${layer} SYMBOLIC)
  endforeach()

  add_library(limbmatch_${name} STATIC ${L_SOURCES})
  target_include_directories(limbmatch_${name} PRIVATE
    ${CMAKE_CURRENT_BINARY_DIR}/layers/${name}/include ${LIMBMATCH_GENERATED_INCLUDE})
  target_compile_features(limbmatch_${name} PUBLIC cxx_std_20)
  target_compile_options(limbmatch_${name} PRIVATE ${LIMBMATCH_WARNINGS})
  set_target_properties(limbmatch_${name} PROPERTIES POSITION_INDEPENDENT_CODE ON
                                                     EXPORT_NAME layer_${name})
  foreach(dep IN LISTS L_LAYERS)
    target_link_libraries(limbmatch_${name} PUBLIC limbmatch_${dep})
  endforeach()
  target_link_libraries(limbmatch_${name} PUBLIC ${L_PUBLIC} PRIVATE ${L_PRIVATE})
  set(LIMBMATCH_LAYERS ${LIMBMATCH_LAYERS} ${name} PARENT_SCOPE)
  set_property(GLOBAL APPEND PROPERTY LIMBMATCH_LAYER_TARGETS limbmatch_${name})
endfunction()
