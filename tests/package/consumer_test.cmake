# Package.ConsumerBuildsAgainstInstalledPackage (tests/package.cmake), run as
# cmake -P: installs the build into a fresh prefix, builds examples/consumer
# against it with find_package(limbmatch), runs it from its build tree and
# installed into the prefix, and checks what it prints; then builds
# examples/service (find_package(limbmatch COMPONENTS service), the embedded
# solver service) and runs it.
#   -DBUILD_DIR= -DSOURCE_DIR= -DWORK_DIR= -DGENERATOR= -DCXX_COMPILER=
#   -DLAUNCHER= -DBUILD_TYPE= -DLIBDIR= -DBINDIR= -DWITH_IPOPT= -DVERSION=

function(run what)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "${what} failed (${rc}):\n${ARGN}\n${out}\n${err}")
  endif()
  set(out "${out}" PARENT_SCOPE)
endfunction()

function(expect text pattern)
  if(NOT text MATCHES "${pattern}")
    message(FATAL_ERROR "expected output matching `${pattern}`, got:\n${text}")
  endif()
endfunction()

set(prefix ${WORK_DIR}/prefix)
set(consumer ${WORK_DIR}/consumer-build)
set(embedder ${WORK_DIR}/service-build)
file(REMOVE_RECURSE ${WORK_DIR})

run("install" ${CMAKE_COMMAND} --install ${BUILD_DIR} --prefix ${prefix})

# Consumers need neither Boost nor CLI11 nor Ipopt (the build's private,
# header-only or loaded-at-run-time dependencies), nor, unless they ask for
# the service, cpp-httplib (pkg-config) or SQLite.
file(GLOB targets_files ${prefix}/${LIBDIR}/cmake/limbmatch/limbmatchTargets*.cmake)
foreach(f IN LISTS targets_files)
  file(READ ${f} text)
  foreach(private Boost CLI11 PkgConfig SQLite ipopt\\.so\\.)
    if(text MATCHES "${private}")
      message(FATAL_ERROR "${f} refers to ${private}")
    endif()
  endforeach()
endforeach()

set(launcher "")
if(LAUNCHER)
  set(launcher -DCMAKE_CXX_COMPILER_LAUNCHER=${LAUNCHER})
endif()
run("configure the consumer" ${CMAKE_COMMAND} -S ${SOURCE_DIR}/examples/consumer -B ${consumer}
    -G ${GENERATOR} -DCMAKE_BUILD_TYPE=${BUILD_TYPE} -DCMAKE_CXX_COMPILER=${CXX_COMPILER}
    ${launcher} -DCMAKE_PREFIX_PATH=${prefix})
run("build the consumer" ${CMAKE_COMMAND} --build ${consumer})

# From its build tree: the Ipopt module of the build it was installed from.
run("run the consumer" ${consumer}/limbmatch_consumer)
message(STATUS "limbmatch_consumer:\n${out}")
expect("${out}" "limbmatch ${VERSION}: a = 0\\.1550, d = 0\\.6500, e = 4\\.3000, f = 1\\.9800")
expect("${out}" "search: [0-9]+ of [0-9]+ grid designs match, the lightest [0-9.]+ kg")
expect("${out}" "verify grid design: verified\n")
expect("${out}" "verify refined design: verified\n")
set(module ${prefix}/${LIBDIR}/limbmatch/limbmatch_ipopt.so)
if(WITH_IPOPT)
  expect("${out}" "refine \\(ipopt\\): converged")
  # Named by the environment: the installed module.
  run("run the consumer with LIMBMATCH_IPOPT_MODULE" ${CMAKE_COMMAND} -E env
      LIMBMATCH_IPOPT_MODULE=${module} ${consumer}/limbmatch_consumer)
  expect("${out}" "ipopt: ${module}\nrefine \\(ipopt\\): converged")
else()
  expect("${out}" "ipopt: this limbmatch was built without Ipopt")
  expect("${out}" "refine \\(nlopt_slsqp\\): converged")
endif()

# Installed beside limbmatch: the module found relative to the program.
run("install the consumer" ${CMAKE_COMMAND} --install ${consumer} --prefix ${prefix})
run("run the installed consumer" ${prefix}/${BINDIR}/limbmatch_consumer)
if(WITH_IPOPT)
  expect("${out}" "ipopt: ${module}\nrefine \\(ipopt\\): converged")
endif()
expect("${out}" "verify refined design: verified\n")

run("installed limbmatch --version" ${prefix}/${BINDIR}/limbmatch --version)
expect("${out}" "^${VERSION}")
# `limbmatch serve` is the installed limbmatch-serve beside it.
run("installed limbmatch serve --help" ${prefix}/${BINDIR}/limbmatch serve --help)
expect("${out}" "Usage: limbmatch serve")
expect("${out}" "--max-running")

# The service, embedded: its own set of targets, with httplib and SQLite.
if(NOT EXISTS ${prefix}/${LIBDIR}/cmake/limbmatch/limbmatchServiceTargets.cmake)
  message(FATAL_ERROR "limbmatchServiceTargets.cmake is not installed")
endif()
run("configure the service embedder" ${CMAKE_COMMAND} -S ${SOURCE_DIR}/examples/service -B ${embedder}
    -G ${GENERATOR} -DCMAKE_BUILD_TYPE=${BUILD_TYPE} -DCMAKE_CXX_COMPILER=${CXX_COMPILER}
    ${launcher} -DCMAKE_PREFIX_PATH=${prefix})
run("build the service embedder" ${CMAKE_COMMAND} --build ${embedder})
run("run the service embedder" ${embedder}/limbmatch_embedded_service ${WORK_DIR}/service-data)
message(STATUS "limbmatch_embedded_service:\n${out}")
expect("${out}" "status line: HTTP/1.1 200 OK\nhealth: ok\nstopped\n")
if(NOT EXISTS ${WORK_DIR}/service-data/jobs.sqlite)
  message(FATAL_ERROR "the embedded service kept no job records in ${WORK_DIR}/service-data")
endif()
