# LIMBMATCH_FUZZ: libFuzzer harnesses (fuzz/) and their short runs as tests.
# Clang only. Every target of the project is compiled with libFuzzer's
# coverage instrumentation (-fsanitize=fuzzer-no-link) and with address and
# undefined-behaviour sanitizers (added to LIMBMATCH_SANITIZE when missing);
# the harnesses link -fsanitize=fuzzer,address,undefined.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "LIMBMATCH_FUZZ needs clang (libFuzzer); CMAKE_CXX_COMPILER is "
                      "${CMAKE_CXX_COMPILER_ID} ${CMAKE_CXX_COMPILER}. Configure a separate "
                      "build directory with -DCMAKE_CXX_COMPILER=clang++ (Debian: clang, "
                      "libclang-rt-14-dev).")
endif()
foreach(sanitizer address undefined)
  if(NOT "${sanitizer}" IN_LIST LIMBMATCH_SANITIZE_LIST)
    list(APPEND LIMBMATCH_SANITIZE_LIST ${sanitizer})
  endif()
endforeach()
