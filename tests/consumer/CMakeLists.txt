# A robot-software project that uses an installed dmc, exactly as the README shows.
cmake_minimum_required(VERSION 3.16)
project(dmc_consumer LANGUAGES CXX)
find_package(dmc CONFIG REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE dmc::dmc dmc::urdf)
