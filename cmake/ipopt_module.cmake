# The Ipopt backend as a module of its own (included from src/CMakeLists.txt,
# after the search layer): limbmatch_ipopt.so holds src/search/refine_ipopt.cpp
# and links Ipopt (with MUMPS, LAPACK, gfortran); nothing else does. The
# search layer (src/search/ipopt_module.cpp) dlopens it on the first Ipopt
# solve, so that programs that never refine with Ipopt never load it.
#
# Set at the top level: LIMBMATCH_HAVE_IPOPT (option LIMBMATCH_WITH_IPOPT and
# pkg-config found ipopt) and LIMBMATCH_IPOPT_MODULE_DIR (lib/limbmatch).

set(limbmatch_module_name limbmatch_ipopt${CMAKE_SHARED_MODULE_SUFFIX})

if(LIMBMATCH_HAVE_IPOPT)
  add_library(limbmatch_ipopt MODULE search/refine_ipopt.cpp)
  # The module sees no limbmatch header but its own interface (ipopt_module.hpp).
  target_link_libraries(limbmatch_ipopt PRIVATE PkgConfig::IPOPT)
  # Ipopt 3.11's headers stop at "don't have header file for stddef" without it.
  target_compile_definitions(limbmatch_ipopt PRIVATE HAVE_CSTDDEF)
  target_compile_features(limbmatch_ipopt PRIVATE cxx_std_20)
  target_compile_options(limbmatch_ipopt PRIVATE ${LIMBMATCH_WARNINGS})
  set_target_properties(limbmatch_ipopt PROPERTIES
    PREFIX ""
    LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/${LIMBMATCH_IPOPT_MODULE_DIR}
    CXX_VISIBILITY_PRESET hidden
    VISIBILITY_INLINES_HIDDEN ON
    EXPORT_NAME ipopt_module)
  # Whatever links the search layer finds the module built.
  add_dependencies(limbmatch_search limbmatch_ipopt)

  # Where the loader looks (after $LIMBMATCH_IPOPT_MODULE): beside the program
  # as installed (relative, so a moved prefix still works), the build tree,
  # the configured install prefix.
  file(RELATIVE_PATH limbmatch_module_relative ${CMAKE_INSTALL_FULL_BINDIR}
       ${CMAKE_INSTALL_FULL_LIBDIR}/limbmatch/${limbmatch_module_name})
  set_source_files_properties(search/ipopt_module.cpp PROPERTIES COMPILE_DEFINITIONS
    "LIMBMATCH_WITH_IPOPT=1;LIMBMATCH_IPOPT_RELATIVE=\"${limbmatch_module_relative}\";LIMBMATCH_IPOPT_BUILD=\"$<TARGET_FILE:limbmatch_ipopt>\";LIMBMATCH_IPOPT_INSTALL=\"${CMAKE_INSTALL_FULL_LIBDIR}/limbmatch/${limbmatch_module_name}\"")
else()
  set_source_files_properties(search/ipopt_module.cpp PROPERTIES COMPILE_DEFINITIONS
    "LIMBMATCH_WITH_IPOPT=0")
endif()
