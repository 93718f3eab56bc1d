# A project of its own that uses an installed limbmatch:
#   cmake --install build --prefix /opt/limbmatch
#   cmake -S examples/consumer -B build-consumer -DCMAKE_PREFIX_PATH=/opt/limbmatch
#   cmake --build build-consumer && build-consumer/limbmatch_consumer
cmake_minimum_required(VERSION 3.22)
project(limbmatch_consumer LANGUAGES CXX)

find_package(limbmatch 0.1 REQUIRED)

add_executable(limbmatch_consumer main.cpp)
target_link_libraries(limbmatch_consumer PRIVATE limbmatch::limbmatch)
install(TARGETS limbmatch_consumer)
