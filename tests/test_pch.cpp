// The object the shared precompiled headers of the test programs are built
// with (tests/CMakeLists.txt); it compiles to nothing.
