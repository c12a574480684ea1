# A project of its own that uses an installed tenon, as another team's would: tests/install runs
# it against a copy installed into a scratch prefix.
cmake_minimum_required(VERSION 3.22)
project(tenon_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(tenon REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE tenon::tenon)
