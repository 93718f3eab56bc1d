# The Python package limbmatch: python/limbmatch/*.py around the compiled
# _limbmatch (bindings/), assembled in the build tree as
# build/python/limbmatch/ so that PYTHONPATH=build/python imports it, and
# installed by `cmake --install BUILD --component python` into
# LIMBMATCH_PYTHON_INSTALL_DIR (pip's setup.py does the same).
set(LIMBMATCH_PYTHON_TREE ${PROJECT_BINARY_DIR}/python)
set(LIMBMATCH_PYTHON_INSTALL_DIR
    ${CMAKE_INSTALL_LIBDIR}/python${Python_VERSION_MAJOR}.${Python_VERSION_MINOR}/site-packages
    CACHE PATH "Where the python component installs the package (relative: below the prefix)")

# NO_EXTRAS: no link-time optimisation (the library it links is built without)
# and no stripping.
pybind11_add_module(_limbmatch NO_EXTRAS bindings/module.cpp bindings/json_convert.cpp
                    bindings/interruptible.cpp)
target_link_libraries(_limbmatch PRIVATE limbmatch::limbmatch TBB::tbb)
target_compile_options(_limbmatch PRIVATE ${LIMBMATCH_WARNINGS})
set_target_properties(_limbmatch PROPERTIES
  LIBRARY_OUTPUT_DIRECTORY ${LIMBMATCH_PYTHON_TREE}/limbmatch)

set(package_files __init__.py _limbmatch.pyi py.typed)
set(staged "")
foreach(f IN LISTS package_files)
  add_custom_command(OUTPUT ${LIMBMATCH_PYTHON_TREE}/limbmatch/${f}
    COMMAND ${CMAKE_COMMAND} -E copy_if_different ${CMAKE_CURRENT_SOURCE_DIR}/limbmatch/${f}
            ${LIMBMATCH_PYTHON_TREE}/limbmatch/${f}
    DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/limbmatch/${f})
  list(APPEND staged ${LIMBMATCH_PYTHON_TREE}/limbmatch/${f})
endforeach()
add_custom_target(limbmatch_python_files ALL DEPENDS ${staged})
add_dependencies(_limbmatch limbmatch_python_files)

install(TARGETS _limbmatch LIBRARY DESTINATION ${LIMBMATCH_PYTHON_INSTALL_DIR}/limbmatch
        COMPONENT python EXCLUDE_FROM_ALL)
list(TRANSFORM package_files PREPEND ${CMAKE_CURRENT_SOURCE_DIR}/limbmatch/)
install(FILES ${package_files} DESTINATION ${LIMBMATCH_PYTHON_INSTALL_DIR}/limbmatch
        COMPONENT python EXCLUDE_FROM_ALL)
# The Ipopt backend beside the extension (limbmatch/__init__.py points the
# loader at it), so that an installed package refines with Ipopt too.
if(LIMBMATCH_HAVE_IPOPT)
  install(TARGETS limbmatch_ipopt LIBRARY DESTINATION ${LIMBMATCH_PYTHON_INSTALL_DIR}/limbmatch
          COMPONENT python EXCLUDE_FROM_ALL)
endif()
