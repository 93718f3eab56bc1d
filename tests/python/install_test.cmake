# Installs the python component into PREFIX and imports it from there with
# a clean environment: the package found is the installed one, and it works.
file(REMOVE_RECURSE ${PREFIX})
execute_process(COMMAND ${CMAKE_COMMAND} --install ${BUILD_DIR} --component python
                        --prefix ${PREFIX}
                RESULT_VARIABLE rc OUTPUT_QUIET)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "cmake --install --component python failed: ${rc}")
endif()
if(IS_ABSOLUTE "${PACKAGE_DIR}")
  set(site ${PACKAGE_DIR})
else()
  set(site ${PREFIX}/${PACKAGE_DIR})
endif()
set(script [=[
import json, os, sys
import limbmatch
assert os.path.realpath(limbmatch.__file__).startswith(os.path.realpath(sys.argv[1])), limbmatch.__file__
c = limbmatch.coefficients(json.load(open(sys.argv[2])))
assert set(c) == set("abdefhks"), c
print("installed limbmatch", limbmatch.__version__, "from", os.path.dirname(limbmatch.__file__))
]=])
execute_process(COMMAND ${CMAKE_COMMAND} -E env PYTHONPATH=${site} PYTHONNOUSERSITE=1
                        ${PYTHON} -c "${script}" ${site} ${PROBLEM}
                WORKING_DIRECTORY ${PREFIX}
                RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "importing the installed package failed: ${rc}")
endif()
