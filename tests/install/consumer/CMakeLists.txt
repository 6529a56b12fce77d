# A project outside posec's tree that uses the installed package, as a user's would.
cmake_minimum_required(VERSION 3.25)
project(posec_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
find_package(posec REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE posec::posec)
