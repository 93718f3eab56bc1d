# A program of its own that embeds limbmatch's solver service (the server of
# `limbmatch serve`) from an installed limbmatch:
#   cmake --install build --prefix /opt/limbmatch
#   cmake -S examples/service -B build-service -DCMAKE_PREFIX_PATH=/opt/limbmatch
#   cmake --build build-service && build-service/limbmatch_embedded_service DATA_DIR
cmake_minimum_required(VERSION 3.22)
project(limbmatch_embedded_service LANGUAGES CXX)

find_package(limbmatch 0.1 REQUIRED COMPONENTS service)

add_executable(limbmatch_embedded_service main.cpp)
target_link_libraries(limbmatch_embedded_service PRIVATE limbmatch::service)
