// Linked into every program of a build with AddressSanitizer (CMakeLists.txt,
// LIMBMATCH_SANITIZE): the defaults its runtime reads before ASAN_OPTIONS.
//
// intercept_tls_get_addr=0: LLVM 14's LeakSanitizer crashes at exit
// ("Tracer caught signal 11", exit 1) in a process that has loaded the
// Ipopt module, walking a bogus dynamic-TLS range of its libraries; without
// the interception it scans the threads' TLS as usual and reports no leak.
extern "C" const char* __asan_default_options() { return "intercept_tls_get_addr=0"; }
