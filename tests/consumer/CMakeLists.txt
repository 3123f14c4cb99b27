# A separate project that uses the installed SAMP client package the way a
# game engine would. Built by run_consumer_test.sh against a temporary install
# prefix; not part of the main build.
cmake_minimum_required(VERSION 3.16)
project(samp_consumer LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(samp 0.1 CONFIG REQUIRED)

add_executable(samp_consumer main.cc)
target_link_libraries(samp_consumer PRIVATE samp::client)
